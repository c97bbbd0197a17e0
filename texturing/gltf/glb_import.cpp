// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/glb_import.h"

#include <tiny_gltf.h>

#include <cmath>
#include <cstring>

#include "core/error.h"

namespace hullmap {
namespace {

// The accessor a primitive names, checked to be one of `type` (VEC3, say)
// and `component` (FLOAT, say).
const tinygltf::Accessor& accessorOf(const tinygltf::Model& model, int index, int type, int component,
                                     const std::string& path, const std::string& what) {
  if (index < 0 || index >= static_cast<int>(model.accessors.size())) {
    throw InputError(path + ": " + what + " names an accessor the model does not have");
  }
  const tinygltf::Accessor& accessor = model.accessors[index];
  if (accessor.type != type || accessor.componentType != component || accessor.normalized) {
    throw InputError(path + ": " + what + " not stored as hullmap writes it (unnormalised " +
                     (component == TINYGLTF_COMPONENT_TYPE_FLOAT ? "floats" : "unsigned integers") + ")");
  }
  return accessor;
}

// The elements of an accessor, `Element` one of them (a float vector or an
// index), read from a tightly packed or strided buffer view.
template <typename Element>
std::vector<Element> elementsOf(const tinygltf::Model& model, const tinygltf::Accessor& accessor, const std::string& path) {
  if (accessor.bufferView < 0 || accessor.bufferView >= static_cast<int>(model.bufferViews.size())) {
    throw InputError(path + ": an accessor without a buffer view");
  }
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || view.buffer >= static_cast<int>(model.buffers.size())) {
    throw InputError(path + ": a buffer view without a buffer");
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  const size_t size = sizeof(Element), stride = view.byteStride ? view.byteStride : size;
  const size_t first = view.byteOffset + accessor.byteOffset;
  // Checked without a product that could wrap round.
  const bool fits = accessor.count == 0 ||
                    (stride >= size && first <= data.size() && data.size() - first >= size &&
                     accessor.count - 1 <= (data.size() - first - size) / stride);
  if (!fits) throw InputError(path + ": an accessor runs past the end of its buffer");
  std::vector<Element> elements(accessor.count);
  for (size_t i = 0; i < accessor.count; ++i) std::memcpy(&elements[i], data.data() + first + i * stride, size);
  return elements;
}

// The float vectors of a primitive's attribute, every coordinate finite.
template <int N>
std::vector<std::array<float, N>> finiteVectorsOf(const tinygltf::Model& model, int index, const std::string& path,
                                                  const std::string& what) {
  const tinygltf::Accessor& accessor =
      accessorOf(model, index, N == 3 ? TINYGLTF_TYPE_VEC3 : TINYGLTF_TYPE_VEC2, TINYGLTF_COMPONENT_TYPE_FLOAT, path, what);
  std::vector<std::array<float, N>> vectors = elementsOf<std::array<float, N>>(model, accessor, path);
  for (const auto& vector : vectors) {
    for (const float value : vector) {
      if (!std::isfinite(value)) throw InputError(path + ": " + what + " that is not finite");
    }
  }
  return vectors;
}

// A primitive's triangles, whichever width its indices have.
std::vector<std::array<std::uint32_t, 3>> facesOf(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                                                  size_t vertices, const std::string& path) {
  if (primitive.mode != TINYGLTF_MODE_TRIANGLES || primitive.indices < 0) {
    throw InputError(path + ": a primitive that is not indexed triangles");
  }
  if (primitive.indices >= static_cast<int>(model.accessors.size())) {
    throw InputError(path + ": a primitive names an accessor the model does not have");
  }
  std::vector<std::uint32_t> indices;
  if (model.accessors[primitive.indices].componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
    const std::vector<std::uint16_t> narrow = elementsOf<std::uint16_t>(
        model, accessorOf(model, primitive.indices, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, path, "indices"),
        path);
    indices.assign(narrow.begin(), narrow.end());
  } else {
    indices = elementsOf<std::uint32_t>(
        model, accessorOf(model, primitive.indices, TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, path, "indices"),
        path);
  }
  if (indices.size() % 3 != 0) throw InputError(path + ": a primitive's indices are not whole triangles");
  std::vector<std::array<std::uint32_t, 3>> faces(indices.size() / 3);
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int i = 0; i < 3; ++i) {
      if (indices[3 * f + i] >= vertices) throw InputError(path + ": a face names a vertex the primitive does not have");
      faces[f][i] = indices[3 * f + i];
    }
  }
  return faces;
}

// A material's base colour texture as a BGR page; empty where it has none.
cv::Mat3b textureOf(const tinygltf::Model& model, int material_index, const std::string& path) {
  if (material_index < 0 || material_index >= static_cast<int>(model.materials.size())) return {};
  const int texture = model.materials[material_index].pbrMetallicRoughness.baseColorTexture.index;
  if (texture < 0) return {};
  if (texture >= static_cast<int>(model.textures.size())) throw InputError(path + ": a material names a texture the model does not have");
  const int source = model.textures[texture].source;
  if (source < 0 || source >= static_cast<int>(model.images.size())) throw InputError(path + ": a texture without an image");
  const tinygltf::Image& image = model.images[source];
  if (image.bits != 8 || (image.component != 3 && image.component != 4) ||
      image.image.size() != static_cast<size_t>(image.width) * image.height * image.component) {
    throw InputError(path + ": a texture page that is not an 8-bit colour image");
  }
  cv::Mat3b page(image.height, image.width);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const unsigned char* rgb = &image.image[(static_cast<size_t>(y) * image.width + x) * image.component];
      page(y, x) = cv::Vec3b(rgb[2], rgb[1], rgb[0]);
    }
  }
  return page;
}

}  // namespace

TexturedModel readTexturedGlb(const std::string& path) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetStoreOriginalJSONForExtrasAndExtensions(true);
  std::string error, warning;
  if (!loader.LoadBinaryFromFile(&model, &error, &warning, path)) {
    throw InputError(path + ": not a readable glTF binary (" + (error.empty() ? warning : error) + ")");
  }
  if (model.nodes.size() != 1 || model.nodes[0].mesh < 0 || model.meshes.size() != 1) {
    throw InputError(path + ": not a hullmap model (one node holding one mesh)");
  }
  const tinygltf::Node& node = model.nodes[0];
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  if (node.translation.size() == 3) origin = {node.translation[0], node.translation[1], node.translation[2]};
  if (!node.rotation.empty() || !node.scale.empty() || !node.matrix.empty()) {
    throw InputError(path + ": not a hullmap model (its node does more than translate)");
  }

  TexturedModel result;
  try {
    result.extras = model.asset.extras_json_string.empty() ? nlohmann::json::object()
                                                           : nlohmann::json::parse(model.asset.extras_json_string);
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": its asset.extras is not JSON");
  }
  for (const tinygltf::Primitive& primitive : model.meshes[0].primitives) {
    const auto position = primitive.attributes.find("POSITION");
    if (position == primitive.attributes.end()) throw InputError(path + ": a primitive without POSITION");
    std::vector<Eigen::Vector3f> positions;
    for (const auto& local : finiteVectorsOf<3>(model, position->second, path, "a position")) {
      positions.push_back((Eigen::Vector3d(local[0], local[1], local[2]) + origin).cast<float>());
    }
    std::vector<std::array<std::uint32_t, 3>> faces = facesOf(model, primitive, positions.size(), path);
    cv::Mat3b page = textureOf(model, primitive.material, path);
    const auto uv = primitive.attributes.find("TEXCOORD_0");
    if (!page.empty()) {
      if (uv == primitive.attributes.end()) throw InputError(path + ": a textured primitive without TEXCOORD_0");
      TexturePage& textured = result.textured.pages.emplace_back();
      textured.image = std::move(page);
      textured.positions = std::move(positions);
      for (const auto& st : finiteVectorsOf<2>(model, uv->second, path, "a texture coordinate")) {
        textured.uvs.emplace_back(st[0], st[1]);
      }
      if (textured.uvs.size() != textured.positions.size()) throw InputError(path + ": fewer texture coordinates than vertices");
      textured.faces = std::move(faces);
      continue;
    }
    TriangleMesh& untextured = result.textured.untextured;
    const auto first = static_cast<std::uint32_t>(untextured.positions.size());
    untextured.positions.insert(untextured.positions.end(), positions.begin(), positions.end());
    for (auto face : faces) {
      for (std::uint32_t& vertex : face) vertex += first;
      untextured.faces.push_back(face);
    }
  }
  return result;
}

}  // namespace hullmap
