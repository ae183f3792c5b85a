// PLY (ascii, binary_little_endian, binary_big_endian). Reads the "vertex" element's x y z,
// nx ny nz and texture coordinates (u v, s t or texture_u texture_v) and the "face" element's
// vertex_indices (or vertex_index) list; every other element and property is read past.
// Texture coordinates follow OpenGL (v up), as MeshLab and Blender write them, and become glTF's:
// (u, 1 - v).
#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline::detail {
namespace {

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool parse_type(const std::string& s, Type& t) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
      {"ushort", Type::kUint16},  {"uint16", Type::kUint16},   {"int", Type::kInt32},
      {"int32", Type::kInt32},    {"uint", Type::kUint32},     {"uint32", Type::kUint32},
      {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
      {"float64", Type::kFloat64}};
  for (const auto& [name, type] : kNames) {
    if (s == name) {
      t = type;
      return true;
    }
  }
  return false;
}

size_t size_of(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool list = false;
  Type count_type = Type::kUint8;
};

struct Element {
  std::string name;
  size_t count = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kLittle, kBig };

// Reads values one at a time from the body, ascii or binary, tracking the byte offset.
class Body {
 public:
  Body(const std::filesystem::path& file, std::string data, size_t offset, Format format)
      : file_(file), data_(std::move(data)), pos_(offset), format_(format) {}

  double read(Type t, const std::string& where) {
    if (format_ == Format::kAscii) return read_ascii(where);
    const size_t n = size_of(t);
    if (pos_ + n > data_.size()) {
      fail(file_, "byte " + std::to_string(pos_), "unexpected end of file in " + where);
    }
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == Format::kBig) != (std::endian::native == std::endian::big);
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case Type::kInt8:
        return double(static_cast<int8_t>(b[0]));
      case Type::kUint8:
        return double(b[0]);
      case Type::kInt16:
        return double(load<int16_t>(b));
      case Type::kUint16:
        return double(load<uint16_t>(b));
      case Type::kInt32:
        return double(load<int32_t>(b));
      case Type::kUint32:
        return double(load<uint32_t>(b));
      case Type::kFloat32:
        return double(load<float>(b));
      case Type::kFloat64:
        return load<double>(b);
    }
    return 0;
  }

 private:
  template <class T>
  static T load(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }
  double read_ascii(const std::string& where) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    size_t end = pos_;
    while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    if (end == pos_)
      fail(file_, "byte " + std::to_string(pos_), "unexpected end of file in " + where);
    double v = 0;
    const char* first = data_.data() + pos_ + (data_[pos_] == '+' ? 1 : 0);
    const auto r = std::from_chars(first, data_.data() + end, v);
    if (r.ec != std::errc() || r.ptr != data_.data() + end) {
      fail(file_, "byte " + std::to_string(pos_),
           "not a number in " + where + ": '" +
               data_.substr(pos_, std::min<size_t>(end - pos_, 20)) + "'");
    }
    pos_ = end;
    return v;
  }

  const std::filesystem::path& file_;
  std::string data_;
  size_t pos_;
  Format format_;
};

}  // namespace

TriangleMesh read_ply(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "", "cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string data = ss.str();

  // Header: text lines up to "end_header".
  std::vector<Element> elements;
  Format format = Format::kAscii;
  bool have_format = false;
  size_t pos = 0, line_no = 0;
  bool ended = false;
  while (pos < data.size() && !ended) {
    size_t eol = data.find('\n', pos);
    if (eol == std::string::npos) fail(file, "", "the header has no end_header line");
    std::string line = data.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = eol + 1;
    ++line_no;
    const std::string where = "line " + std::to_string(line_no);
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (line_no == 1) {
      if (word != "ply") fail(file, where, "not a PLY file (no 'ply' magic)");
      continue;
    }
    if (word == "format") {
      std::string f, version;
      ls >> f >> version;
      if (f == "ascii") {
        format = Format::kAscii;
      } else if (f == "binary_little_endian") {
        format = Format::kLittle;
      } else if (f == "binary_big_endian") {
        format = Format::kBig;
      } else {
        fail(file, where, "unknown PLY format '" + f + "'");
      }
      have_format = true;
    } else if (word == "element") {
      Element e;
      long long count = -1;
      ls >> e.name >> count;
      if (e.name.empty() || count < 0) fail(file, where, "expected 'element <name> <count>'");
      e.count = size_t(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) fail(file, where, "a property before any element");
      Property p;
      std::string type;
      ls >> type;
      if (type == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.list = true;
        if (!parse_type(ct, p.count_type) || !parse_type(it, p.type)) {
          fail(file, where, "unknown list types '" + ct + " " + it + "'");
        }
      } else {
        ls >> p.name;
        if (!parse_type(type, p.type)) fail(file, where, "unknown property type '" + type + "'");
      }
      if (p.name.empty()) fail(file, where, "a property without a name");
      elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      ended = true;
    } else if (word != "comment" && word != "obj_info" && !word.empty()) {
      fail(file, where, "unexpected header line '" + line + "'");
    }
  }
  if (!ended) fail(file, "", "the header has no end_header line");
  if (!have_format) fail(file, "", "the header has no format line");

  TriangleMesh mesh;
  mesh.name = file.string();
  PolygonBuilder builder(mesh, file);
  Body body(file, std::move(data), pos, format);
  bool have_vertices = false;
  std::vector<int64_t> idx;
  for (const Element& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    // Vertex property slots: 0-2 position, 3-5 normal, 6-7 uv; -1 unused.
    std::vector<int> slot(e.properties.size(), -1);
    int face_list = -1;
    bool has_normals = false, has_uvs = false;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      if (is_vertex && !p.list) {
        static const std::pair<const char*, int> kSlots[] = {
            {"x", 0}, {"y", 1}, {"z", 2}, {"nx", 3}, {"ny", 4},        {"nz", 5},
            {"u", 6}, {"v", 7}, {"s", 6}, {"t", 7},  {"texture_u", 6}, {"texture_v", 7}};
        for (const auto& [name, s] : kSlots) {
          if (p.name == name) slot[k] = s;
        }
        has_normals = has_normals || (slot[k] >= 3 && slot[k] <= 5);
        has_uvs = has_uvs || slot[k] >= 6;
      }
      if (is_face && p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        face_list = int(k);
    }
    if (is_vertex) {
      int seen = 0;
      for (int s : slot) seen |= s >= 0 ? 1 << s : 0;
      if ((seen & 7) != 7) fail(file, "", "the vertex element lacks x, y or z");
      if (has_normals && (seen & 0x38) != 0x38) has_normals = false;
      if (has_uvs && (seen & 0xC0) != 0xC0) has_uvs = false;
      have_vertices = true;
    }
    if (is_face && face_list < 0) fail(file, "", "the face element has no vertex_indices list");
    for (size_t i = 0; i < e.count; ++i) {
      const std::string where = e.name + " " + std::to_string(i);
      double v[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (p.list) {
          const double n = body.read(p.count_type, where);
          if (n < 0 || n > 1e6 || n != std::floor(n))
            fail(file, where, "bad list length " + std::to_string(n));
          if (int(k) == face_list) idx.resize(size_t(n));
          for (size_t j = 0; j < size_t(n); ++j) {
            const double x = body.read(p.type, where);
            if (int(k) == face_list) idx[j] = int64_t(x);
          }
        } else {
          const double x = body.read(p.type, where);
          if (slot[k] >= 0) v[slot[k]] = x;
        }
      }
      if (is_vertex) {
        mesh.positions.push_back({float(v[0]), float(v[1]), float(v[2])});
        if (has_normals) mesh.normals.push_back({float(v[3]), float(v[4]), float(v[5])});
        if (has_uvs) mesh.uvs.push_back({float(v[6]), float(1.0 - v[7])});
      } else if (is_face) {
        builder.add(idx, "face " + std::to_string(i));
      }
    }
  }
  if (!have_vertices) fail(file, "", "no vertex element");
  builder.finish();
  return mesh;
}

}  // namespace trillium::pipeline::detail
