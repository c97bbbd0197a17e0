// SPDX-License-Identifier: GPL-3.0-or-later
#include "dataset/ply_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace hullmap {
namespace {

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

PlyType typeNamed(const std::string& name, const std::string& path) {
  // Both spellings of the PLY specification (Turk 1994 and the later one).
  static const std::map<std::string, PlyType> kTypes = {
      {"char", PlyType::kInt8},     {"int8", PlyType::kInt8},     {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},   {"short", PlyType::kInt16},   {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16}, {"uint16", PlyType::kUint16}, {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},   {"uint", PlyType::kUint32},   {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32}, {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  const auto found = kTypes.find(name);
  if (found == kTypes.end()) throw InputError(path + ": PLY property type '" + name + "' is not one of PLY's");
  return found->second;
}

size_t sizeOf(PlyType type) {
  switch (type) {
    case PlyType::kInt8:
    case PlyType::kUint8: return 1;
    case PlyType::kInt16:
    case PlyType::kUint16: return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32: return 4;
    case PlyType::kFloat64: return 8;
  }
  return 0;
}

// Little-endian, as the header promised (the check below refuses the rest);
// memcpy because PLY packs its values without alignment.
double valueAt(const char* bytes, PlyType type) {
  switch (type) {
    case PlyType::kInt8: return static_cast<std::int8_t>(*bytes);
    case PlyType::kUint8: return static_cast<std::uint8_t>(*bytes);
    case PlyType::kInt16: { std::int16_t v; std::memcpy(&v, bytes, 2); return v; }
    case PlyType::kUint16: { std::uint16_t v; std::memcpy(&v, bytes, 2); return v; }
    case PlyType::kInt32: { std::int32_t v; std::memcpy(&v, bytes, 4); return v; }
    case PlyType::kUint32: { std::uint32_t v; std::memcpy(&v, bytes, 4); return v; }
    case PlyType::kFloat32: { float v; std::memcpy(&v, bytes, 4); return v; }
    case PlyType::kFloat64: { double v; std::memcpy(&v, bytes, 8); return v; }
  }
  return 0;
}

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

std::vector<Element> readHeader(std::istream& in, const std::string& path) {
  std::string line;
  if (!std::getline(in, line) || line != "ply") throw InputError(path + ": not a PLY file (no 'ply' line first)");
  std::vector<Element> elements;
  bool format_seen = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword == "end_header") {
      if (!format_seen) throw InputError(path + ": PLY header without a format line");
      return elements;
    }
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format != "binary_little_endian") {
        throw InputError(path + ": PLY format '" + format + "': only binary_little_endian is read (MeshLab, CloudCompare and "
                         "Open3D write it)");
      }
      format_seen = true;
    } else if (keyword == "element") {
      Element element;
      long long count = -1;
      words >> element.name >> count;
      if (!words || count < 0) throw InputError(path + ": PLY header line '" + line + "' gives no element count");
      element.count = static_cast<size_t>(count);
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) throw InputError(path + ": PLY property before any element");
      Property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        property.is_list = true;
        property.count_type = typeNamed(count_type, path);
        property.type = typeNamed(item_type, path);
      } else {
        property.type = typeNamed(type, path);
      }
      words >> property.name;
      if (property.name.empty()) throw InputError(path + ": PLY header line '" + line + "' names no property");
      elements.back().properties.push_back(property);
    } else if (keyword != "comment" && keyword != "obj_info" && !keyword.empty()) {
      throw InputError(path + ": PLY header line '" + line + "' is not PLY");
    }
  }
  throw InputError(path + ": PLY header without end_header");
}

// Reads one element's rows. Rows of scalars only have a fixed size and are
// read in large blocks; rows with lists one value at a time.
class ElementReader {
 public:
  ElementReader(std::istream& in, const std::string& path) : in_(in), path_(path) {}

  void read(void* bytes, size_t size) {
    in_.read(static_cast<char*>(bytes), static_cast<std::streamsize>(size));
    if (static_cast<size_t>(in_.gcount()) != size) {
      throw InputError(path_ + ": PLY file shorter than its header says (truncated?)");
    }
  }

 private:
  std::istream& in_;
  const std::string& path_;
};

void readVertices(const Element& element, ElementReader& reader, PlyContent& content, const std::string& path) {
  size_t row_size = 0;
  for (const Property& property : element.properties) {
    if (property.is_list) throw InputError(path + ": PLY vertex property '" + property.name + "' is a list");
    row_size += sizeOf(property.type);
  }
  content.vertex_count = element.count;
  std::vector<std::vector<float>*> columns;
  for (const Property& property : element.properties) {
    std::vector<float>& column = content.vertex_properties[property.name];
    column.resize(element.count);
    columns.push_back(&column);
  }
  constexpr size_t kRowsPerBlock = 1 << 16;
  std::vector<char> block(row_size * kRowsPerBlock);
  for (size_t first = 0; first < element.count; first += kRowsPerBlock) {
    const size_t rows = std::min(kRowsPerBlock, element.count - first);
    reader.read(block.data(), rows * row_size);
    for (size_t r = 0; r < rows; ++r) {
      const char* row = block.data() + r * row_size;
      for (size_t p = 0; p < element.properties.size(); ++p) {
        (*columns[p])[first + r] = static_cast<float>(valueAt(row, element.properties[p].type));
        row += sizeOf(element.properties[p].type);
      }
    }
  }
  for (const char* axis : {"x", "y", "z"}) {
    if (!content.hasVertexProperty(axis)) throw InputError(path + ": PLY vertices without '" + axis + "'");
    for (float value : content.vertex_properties[axis]) {
      if (!std::isfinite(value)) throw InputError(path + ": PLY vertex coordinate " + axis + " is NaN or infinite");
    }
  }
}

void readFaces(const Element& element, ElementReader& reader, PlyContent& content, const PlyReadOptions& options,
               const std::string& path) {
  content.triangles.reserve(element.count);
  std::vector<std::uint32_t> polygon;
  std::vector<std::pair<std::vector<float>*, float>> scalars;  // this face's, for each of its triangles
  char bytes[8];
  for (size_t f = 0; f < element.count; ++f) {
    polygon.clear();
    scalars.clear();
    for (const Property& property : element.properties) {
      if (!property.is_list) {
        reader.read(bytes, sizeOf(property.type));
        if (std::find(options.face_properties.begin(), options.face_properties.end(), property.name) !=
            options.face_properties.end()) {
          scalars.emplace_back(&content.face_properties[property.name], static_cast<float>(valueAt(bytes, property.type)));
        }
        continue;
      }
      reader.read(bytes, sizeOf(property.count_type));
      const double count = valueAt(bytes, property.count_type);
      if (count < 0) throw InputError(path + ": PLY face " + std::to_string(f) + " has a list of negative length");
      const bool indices = property.name == "vertex_indices" || property.name == "vertex_index";
      for (long i = 0; i < static_cast<long>(count); ++i) {
        reader.read(bytes, sizeOf(property.type));
        if (!indices) continue;
        const double index = valueAt(bytes, property.type);
        if (!(index >= 0 && index < static_cast<double>(content.vertex_count))) {
          throw InputError(path + ": PLY face " + std::to_string(f) + " names vertex " +
                           std::to_string(static_cast<long long>(index)) + " of " + std::to_string(content.vertex_count));
        }
        polygon.push_back(static_cast<std::uint32_t>(index));
      }
    }
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      content.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
      for (auto& [column, value] : scalars) column->push_back(value);
    }
  }
}

// Skips an element neither vertices nor faces (or faces not asked for).
void skipElement(const Element& element, ElementReader& reader) {
  char bytes[8];
  for (size_t row = 0; row < element.count; ++row) {
    for (const Property& property : element.properties) {
      double count = 1;
      if (property.is_list) {
        reader.read(bytes, sizeOf(property.count_type));
        count = valueAt(bytes, property.count_type);
      }
      for (long i = 0; i < static_cast<long>(count); ++i) reader.read(bytes, sizeOf(property.type));
    }
  }
}

}  // namespace

const std::vector<float>& PlyContent::vertexProperty(const std::string& name, const std::string& source) const {
  const auto found = vertex_properties.find(name);
  if (found == vertex_properties.end()) throw InputError(source + ": PLY vertices have no property '" + name + "'");
  return found->second;
}

PlyContent readPly(const std::string& path, const PlyReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot be opened");
  const std::vector<Element> elements = readHeader(in, path);
  ElementReader reader(in, path);
  PlyContent content;
  bool vertices_seen = false;
  for (const Element& element : elements) {
    if (element.name == "vertex") {
      readVertices(element, reader, content, path);
      vertices_seen = true;
    } else if (element.name == "face" && options.faces) {
      if (!vertices_seen) throw InputError(path + ": PLY faces before the vertices");
      readFaces(element, reader, content, options, path);
    } else {
      skipElement(element, reader);
    }
  }
  if (!vertices_seen) throw InputError(path + ": PLY file without vertices");
  return content;
}

std::string plyHeaderStart(const std::vector<std::string>& comments) {
  std::string header = "ply\nformat binary_little_endian 1.0\n";
  for (const std::string& comment : comments) header += "comment " + comment + "\n";
  return header;
}

}  // namespace hullmap
