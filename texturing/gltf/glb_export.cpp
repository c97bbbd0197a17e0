// SPDX-License-Identifier: GPL-3.0-or-later
#include "gltf/glb_export.h"

#include <tiny_gltf.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataset/image_codecs.h"

namespace hullmap {
namespace {

// nlohmann's JSON as tinygltf's value (extras).
tinygltf::Value valueOf(const nlohmann::json& json) {
  switch (json.type()) {
    case nlohmann::json::value_t::object: {
      tinygltf::Value::Object object;
      for (const auto& [key, value] : json.items()) object.emplace(key, valueOf(value));
      return tinygltf::Value(std::move(object));
    }
    case nlohmann::json::value_t::array: {
      tinygltf::Value::Array array;
      for (const nlohmann::json& value : json) array.push_back(valueOf(value));
      return tinygltf::Value(std::move(array));
    }
    case nlohmann::json::value_t::string: return tinygltf::Value(json.get<std::string>());
    case nlohmann::json::value_t::boolean: return tinygltf::Value(json.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return tinygltf::Value(json.get<int>());
    case nlohmann::json::value_t::number_float: return tinygltf::Value(json.get<double>());
    default: return tinygltf::Value();
  }
}

// The binary buffer and its views, each view starting on a 4-byte boundary
// (glTF requires it of every accessor's element).
class BinaryBuffer {
 public:
  explicit BinaryBuffer(tinygltf::Model& model) : model_(model) { model_.buffers.emplace_back(); }

  // A view over `bytes`, for vertex attributes (`target` ARRAY_BUFFER) or indices.
  int addView(const void* bytes, size_t size, int target) {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data.size();
    view.byteLength = size;
    view.target = target;
    const auto* first = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), first, first + size);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }
  void finish() {
    std::vector<unsigned char>& data = model_.buffers[0].data;
    data.resize((data.size() + 3) / 4 * 4, 0);
  }

 private:
  tinygltf::Model& model_;
};

// Unit vertex normals: the mesh's own where they are unit-length once
// normalised, else the area-weighted mean of the faces round the vertex
// (any unit vector for a vertex of no face with area).
std::vector<Eigen::Vector3f> unitNormals(const TriangleMesh& mesh) {
  std::vector<Eigen::Vector3f> from_faces(mesh.positions.size(), Eigen::Vector3f::Zero());
  for (const auto& [a, b, c] : mesh.faces) {
    const Eigen::Vector3f twice_area = (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
    for (const std::uint32_t vertex : {a, b, c}) from_faces[vertex] += twice_area;
  }
  std::vector<Eigen::Vector3f> normals(mesh.positions.size());
  for (size_t i = 0; i < normals.size(); ++i) {
    const bool own = i < mesh.normals.size() && mesh.normals[i].allFinite() && mesh.normals[i].norm() > 1e-6f;
    const Eigen::Vector3f& n = own ? mesh.normals[i] : from_faces[i];
    normals[i] = n.norm() > 0 ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitZ();
  }
  return normals;
}

// The pages' JPEG quality, with full-resolution chroma: the demo dive's
// model is 6.1 MB instead of 17 MB with lossless PNG pages, whose texels
// its pages' differ from by 4.4 grey levels on average (PSNR 32.9 dB),
// about the images' own sensor noise (4.9 grey levels from their blur);
// quality 98 would leave 4.2 for 2.3 times the bytes.
constexpr int kJpegQuality = 90;

// The parts of a model being built, and the local origin its positions are taken from.
class GlbBuilder {
 public:
  explicit GlbBuilder(const Eigen::Vector3d& origin) : origin_(origin), buffer_(model_) {}

  // A material: unlit, double-sided, with a texture (a page's JPEG in the
  // binary buffer) or, texture < 0, white times the vertex colours.
  int addMaterial(const std::string& name, const cv::Mat3b* texture) {
    tinygltf::Material material;
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
    material.pbrMetallicRoughness.metallicFactor = 0;
    material.pbrMetallicRoughness.roughnessFactor = 1;
    material.doubleSided = true;
    material.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
    if (texture) {
      if (model_.samplers.empty()) {
        tinygltf::Sampler sampler;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;
        model_.samplers.push_back(sampler);
      }
      const std::string jpeg = encodeJpeg(*texture, kJpegQuality);
      tinygltf::Image image;
      image.name = name;
      image.mimeType = "image/jpeg";
      image.bufferView = buffer_.addView(jpeg.data(), jpeg.size(), 0);
      model_.images.push_back(image);
      tinygltf::Texture gltf_texture;
      gltf_texture.sampler = 0;
      gltf_texture.source = static_cast<int>(model_.images.size() - 1);
      model_.textures.push_back(gltf_texture);
      material.pbrMetallicRoughness.baseColorTexture.index = static_cast<int>(model_.textures.size() - 1);
    }
    model_.materials.push_back(material);
    return static_cast<int>(model_.materials.size() - 1);
  }

  // A triangle primitive of `mesh` (positions, faces, and colours where it
  // has one per vertex) with texture coordinates where `uvs` is given.
  void addPrimitive(const TriangleMesh& mesh, const std::vector<Eigen::Vector2f>* uvs, int material) {
    const size_t vertices = mesh.positions.size();
    tinygltf::Primitive primitive;
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    primitive.material = material;
    // 16-bit indices reserve 65535 (primitive restart): 32-bit from there on.
    if (vertices < 65535) {
      std::vector<std::uint16_t> indices;
      for (const auto& face : mesh.faces) indices.insert(indices.end(), face.begin(), face.end());
      const int view = buffer_.addView(indices.data(), indices.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      primitive.indices = addAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, indices.size());
    } else {
      std::vector<std::uint32_t> indices;
      for (const auto& face : mesh.faces) indices.insert(indices.end(), face.begin(), face.end());
      const int view = buffer_.addView(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      primitive.indices = addAccessor(view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
    }
    std::vector<Eigen::Vector3f> local(vertices);
    Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), high = -low;
    for (size_t i = 0; i < vertices; ++i) {
      local[i] = (mesh.positions[i].cast<double>() - origin_).cast<float>();
      low = low.cwiseMin(local[i]);
      high = high.cwiseMax(local[i]);
    }
    const int positions = addAccessor(buffer_.addView(local.data(), vertices * 12, TINYGLTF_TARGET_ARRAY_BUFFER),
                                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);
    // Per primitive, as the validator checks them.
    model_.accessors[positions].minValues = {low.x(), low.y(), low.z()};
    model_.accessors[positions].maxValues = {high.x(), high.y(), high.z()};
    primitive.attributes["POSITION"] = positions;
    const std::vector<Eigen::Vector3f> normals = unitNormals(mesh);
    primitive.attributes["NORMAL"] = addAccessor(buffer_.addView(normals.data(), vertices * 12, TINYGLTF_TARGET_ARRAY_BUFFER),
                                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);
    if (uvs) {
      primitive.attributes["TEXCOORD_0"] =
          addAccessor(buffer_.addView(uvs->data(), vertices * 8, TINYGLTF_TARGET_ARRAY_BUFFER),
                      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, vertices);
    } else if (mesh.colours.size() == vertices) {
      // RGBA bytes: an RGB byte triple would break the 4-byte alignment of each element.
      std::vector<std::array<std::uint8_t, 4>> colours(vertices);
      for (size_t i = 0; i < vertices; ++i) colours[i] = {mesh.colours[i][0], mesh.colours[i][1], mesh.colours[i][2], 255};
      primitive.attributes["COLOR_0"] =
          addAccessor(buffer_.addView(colours.data(), vertices * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, vertices, /*normalized=*/true);
    }
    mesh_.primitives.push_back(primitive);
  }

  // The model, in one node translated to the local origin, written to `path`.
  void write(const std::string& path, const nlohmann::json& extras) {
    buffer_.finish();
    mesh_.name = "hull";
    model_.meshes.push_back(mesh_);
    model_.extensionsUsed.push_back("KHR_materials_unlit");
    tinygltf::Node node;
    node.name = "hull";
    node.mesh = 0;
    node.translation = {origin_.x(), origin_.y(), origin_.z()};
    model_.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes = {0};
    model_.scenes.push_back(scene);
    model_.defaultScene = 0;
    model_.asset.version = "2.0";
    model_.asset.generator = "hullmap 0.1.0";
    model_.asset.extras = valueOf(extras);
    std::ostringstream bytes;
    tinygltf::TinyGLTF writer;
    if (!writer.WriteGltfSceneToStream(&model_, bytes, /*prettyPrint=*/false, /*writeBinary=*/true)) {
      throw RuntimeFailure(path + ": the glTF writer failed");
    }
    writeFileAtomically(path, bytes.str(), ExistingFile::kKeep);
  }

 private:
  int addAccessor(int view, int component, int type, size_t count, bool normalized = false) {
    tinygltf::Accessor accessor;
    accessor.bufferView = view;
    accessor.componentType = component;
    accessor.type = type;
    accessor.count = count;
    accessor.normalized = normalized;
    model_.accessors.push_back(accessor);
    return static_cast<int>(model_.accessors.size() - 1);
  }

  Eigen::Vector3d origin_;
  tinygltf::Model model_;
  BinaryBuffer buffer_;
  tinygltf::Mesh mesh_;
};

// The centre of the positions' bounding box, to the millimetre.
Eigen::Vector3d localOrigin(const std::vector<const std::vector<Eigen::Vector3f>*>& position_sets) {
  Eigen::AlignedBox3d box;
  for (const auto* positions : position_sets) {
    for (const Eigen::Vector3f& p : *positions) box.extend(p.cast<double>());
  }
  return (box.center() * 1000).array().round() / 1000;
}

void checkFaces(const std::string& path, const TriangleMesh& mesh) {
  for (const auto& face : mesh.faces) {
    for (const std::uint32_t vertex : face) {
      if (vertex >= mesh.positions.size()) throw InputError(path + ": a face names a vertex the mesh does not have");
    }
  }
}

}  // namespace

void writeGlb(const std::string& path, const TriangleMesh& mesh, const nlohmann::json& extras) {
  if (mesh.faces.empty()) throw InputError(path + ": a mesh without faces has no model to write");
  checkFaces(path, mesh);
  GlbBuilder builder(localOrigin({&mesh.positions}));
  builder.addPrimitive(mesh, nullptr, builder.addMaterial("hull", nullptr));
  builder.write(path, extras);
}

void writeTexturedGlb(const std::string& path, const TexturedMesh& textured, const nlohmann::json& extras) {
  std::vector<const std::vector<Eigen::Vector3f>*> position_sets = {&textured.untextured.positions};
  size_t faces = textured.untextured.faces.size();
  for (const TexturePage& page : textured.pages) {
    position_sets.push_back(&page.positions);
    faces += page.faces.size();
  }
  if (faces == 0) throw InputError(path + ": a mesh without faces has no model to write");
  GlbBuilder builder(localOrigin(position_sets));
  for (size_t p = 0; p < textured.pages.size(); ++p) {
    const TexturePage& page = textured.pages[p];
    TriangleMesh mesh;
    mesh.positions = page.positions;
    mesh.faces = page.faces;
    checkFaces(path, mesh);
    builder.addPrimitive(mesh, &page.uvs, builder.addMaterial("page " + std::to_string(p), &page.image));
  }
  if (!textured.untextured.faces.empty()) {
    checkFaces(path, textured.untextured);
    builder.addPrimitive(textured.untextured, nullptr, builder.addMaterial("unseen", nullptr));
  }
  builder.write(path, extras);
}

nlohmann::json diveDescription(const LoadedDive& loaded) {
  nlohmann::json dive = nlohmann::json::parse(diveToJson(loaded.dive));
  dive.erase("frames");
  dive["folder"] = loaded.folder;
  dive["frames"] = loaded.dive.frames.size();
  dive["first_timestamp_s"] = loaded.dive.frames.front().timestamp_s;
  dive["last_timestamp_s"] = loaded.dive.frames.back().timestamp_s;
  return dive;
}

}  // namespace hullmap
