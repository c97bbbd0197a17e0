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

int addAccessor(tinygltf::Model& model, int view, int component, int type, size_t count, bool normalized = false) {
  tinygltf::Accessor accessor;
  accessor.bufferView = view;
  accessor.componentType = component;
  accessor.type = type;
  accessor.count = count;
  accessor.normalized = normalized;
  model.accessors.push_back(accessor);
  return static_cast<int>(model.accessors.size() - 1);
}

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

}  // namespace

void writeGlb(const std::string& path, const TriangleMesh& mesh, const nlohmann::json& extras) {
  if (mesh.faces.empty()) throw InputError(path + ": a mesh without faces has no model to write");
  const size_t vertices = mesh.positions.size();
  for (const auto& face : mesh.faces) {
    for (const std::uint32_t vertex : face) {
      if (vertex >= vertices) throw InputError(path + ": a face names a vertex the mesh does not have");
    }
  }

  // The local origin: the bounding box's centre, to the millimetre.
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3f& p : mesh.positions) box.extend(p.cast<double>());
  const Eigen::Vector3d origin = (box.center() * 1000).array().round() / 1000;
  std::vector<Eigen::Vector3f> local(vertices);
  Eigen::Vector3f low = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), high = -low;
  for (size_t i = 0; i < vertices; ++i) {
    local[i] = (mesh.positions[i].cast<double>() - origin).cast<float>();
    low = low.cwiseMin(local[i]);
    high = high.cwiseMax(local[i]);
  }
  const std::vector<Eigen::Vector3f> normals = unitNormals(mesh);

  tinygltf::Model model;
  BinaryBuffer buffer(model);
  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;

  // 16-bit indices reserve 65535 (primitive restart): 32-bit from there on.
  if (vertices < 65535) {
    std::vector<std::uint16_t> indices;
    for (const auto& face : mesh.faces) indices.insert(indices.end(), face.begin(), face.end());
    const int view = buffer.addView(indices.data(), indices.size() * 2, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    primitive.indices = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_SCALAR, indices.size());
  } else {
    std::vector<std::uint32_t> indices;
    for (const auto& face : mesh.faces) indices.insert(indices.end(), face.begin(), face.end());
    const int view = buffer.addView(indices.data(), indices.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    primitive.indices = addAccessor(model, view, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
  }
  const int positions = addAccessor(model, buffer.addView(local.data(), vertices * 12, TINYGLTF_TARGET_ARRAY_BUFFER),
                                    TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);
  model.accessors[positions].minValues = {low.x(), low.y(), low.z()};
  model.accessors[positions].maxValues = {high.x(), high.y(), high.z()};
  primitive.attributes["POSITION"] = positions;
  primitive.attributes["NORMAL"] =
      addAccessor(model, buffer.addView(normals.data(), vertices * 12, TINYGLTF_TARGET_ARRAY_BUFFER),
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, vertices);
  if (mesh.colours.size() == vertices) {
    // RGBA bytes: an RGB byte triple would break the 4-byte alignment of each element.
    std::vector<std::array<std::uint8_t, 4>> colours(vertices);
    for (size_t i = 0; i < vertices; ++i) colours[i] = {mesh.colours[i][0], mesh.colours[i][1], mesh.colours[i][2], 255};
    primitive.attributes["COLOR_0"] =
        addAccessor(model, buffer.addView(colours.data(), vertices * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4, vertices, /*normalized=*/true);
  }
  buffer.finish();

  tinygltf::Material material;
  material.name = "hull";
  material.pbrMetallicRoughness.baseColorFactor = {1, 1, 1, 1};
  material.pbrMetallicRoughness.metallicFactor = 0;
  material.pbrMetallicRoughness.roughnessFactor = 1;
  material.doubleSided = true;
  material.extensions["KHR_materials_unlit"] = tinygltf::Value(tinygltf::Value::Object());
  model.materials.push_back(material);
  model.extensionsUsed.push_back("KHR_materials_unlit");
  primitive.material = 0;

  tinygltf::Mesh gltf_mesh;
  gltf_mesh.name = "hull";
  gltf_mesh.primitives.push_back(primitive);
  model.meshes.push_back(gltf_mesh);
  tinygltf::Node node;
  node.name = "hull";
  node.mesh = 0;
  node.translation = {origin.x(), origin.y(), origin.z()};
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.asset.version = "2.0";
  model.asset.generator = "hullmap 0.1.0";
  model.asset.extras = valueOf(extras);

  std::ostringstream bytes;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, bytes, /*prettyPrint=*/false, /*writeBinary=*/true)) {
    throw RuntimeFailure(path + ": the glTF writer failed");
  }
  writeFileAtomically(path, bytes.str(), ExistingFile::kKeep);
}

}  // namespace hullmap
