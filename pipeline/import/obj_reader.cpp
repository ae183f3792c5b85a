// Wavefront OBJ: v (x y z [w] [colour]), vt (u [v [w]]), vn, and f with v, v/vt, v//vn or
// v/vt/vn references (1-based, negative = relative to the end so far), polygons of any size.
// A vertex of the mesh is a distinct (v, vt, vn) triple. Groups, objects, smoothing groups and
// materials (usemtl/mtllib) are read past: the scene assigns the material. Lines ending in '\'
// continue on the next line. Texture coordinates become glTF's: (u, 1 - v).
#include <cctype>
#include <charconv>
#include <fstream>
#include <map>
#include <string_view>
#include <tuple>
#include <vector>

#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline::detail {
namespace {

bool parse_float(std::string_view s, float& out) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_int(std::string_view s, int64_t& out) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
}

}  // namespace

TriangleMesh read_obj(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) fail(file, "", "cannot open the file");
  std::vector<glm::vec3> v, vn;
  std::vector<glm::vec2> vt;
  TriangleMesh mesh;
  mesh.name = file.string();
  PolygonBuilder builder(mesh, file);
  std::map<std::tuple<int64_t, int64_t, int64_t>, uint32_t> vertex_of;  // (v, vt, vn) -> vertex
  std::vector<std::tuple<int64_t, int64_t, int64_t>> triples;           // per mesh vertex
  bool any_uv = false, any_normal = false;

  std::string line, part;
  size_t line_no = 0, faces = 0;
  std::vector<std::string_view> tok;
  std::vector<int64_t> idx;
  while (std::getline(in, line)) {
    ++line_no;
    const size_t first_line = line_no;
    while (!line.empty() && line.back() == '\\' && std::getline(in, part)) {
      line.pop_back();
      line += " " + part;
      ++line_no;
    }
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    split(line, tok);
    if (tok.empty()) continue;
    const std::string where = "line " + std::to_string(first_line);
    auto numbers = [&](size_t lo, float* out) {
      if (tok.size() - 1 < lo) {
        fail(file, where, "'" + std::string(tok[0]) + "' needs " + std::to_string(lo) + " numbers");
      }
      for (size_t k = 0; k < lo; ++k) {
        if (!parse_float(tok[k + 1], out[k]))
          fail(file, where, "not a number: '" + std::string(tok[k + 1]) + "'");
      }
    };
    float x[3] = {0, 0, 0};
    if (tok[0] == "v") {
      numbers(3, x);
      v.push_back({x[0], x[1], x[2]});
    } else if (tok[0] == "vt") {
      numbers(1, x);
      if (tok.size() > 2 && !parse_float(tok[2], x[1]))
        fail(file, where, "not a number: '" + std::string(tok[2]) + "'");
      vt.push_back({x[0], 1.0f - x[1]});  // OBJ's v points up the image; glTF's down
    } else if (tok[0] == "vn") {
      numbers(3, x);
      vn.push_back({x[0], x[1], x[2]});
    } else if (tok[0] == "f") {
      const std::string face = "face " + std::to_string(faces) + " (" + where + ")";
      idx.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        // "a", "a/b", "a//c", "a/b/c" -> up to three references, 0 meaning absent.
        int64_t ref[3] = {0, 0, 0};
        std::string_view s = tok[k];
        for (int c = 0; c < 3 && !s.empty(); ++c) {
          const size_t slash = s.find('/');
          const std::string_view piece = s.substr(0, slash);
          if (!piece.empty() && !parse_int(piece, ref[c])) {
            fail(file, face, "bad vertex reference '" + std::string(tok[k]) + "'");
          }
          s = slash == std::string_view::npos ? std::string_view() : s.substr(slash + 1);
        }
        const size_t sizes[3] = {v.size(), vt.size(), vn.size()};
        const char* names[3] = {"vertex", "texture coordinate", "normal"};
        const char* plural[3] = {"vertices", "texture coordinates", "normals"};
        int64_t resolved[3] = {-1, -1, -1};
        for (int c = 0; c < 3; ++c) {
          if (ref[c] == 0) {
            if (c == 0) fail(file, face, "vertex index 0 (OBJ indices start at 1)");
            continue;
          }
          const int64_t r = ref[c] > 0 ? ref[c] - 1 : int64_t(sizes[c]) + ref[c];
          if (r < 0 || r >= int64_t(sizes[c])) {
            fail(file, face,
                 std::string(names[c]) + " index " + std::to_string(ref[c]) + " out of range (" +
                     std::to_string(sizes[c]) + " " + plural[c] + ")");
          }
          resolved[c] = r;
        }
        any_uv = any_uv || resolved[1] >= 0;
        any_normal = any_normal || resolved[2] >= 0;
        const auto key = std::make_tuple(resolved[0], resolved[1], resolved[2]);
        auto [it, inserted] = vertex_of.try_emplace(key, uint32_t(triples.size()));
        if (inserted) triples.push_back(key);
        idx.push_back(it->second);
      }
      // Positions are filled after the loop; the builder checks counts against them at finish.
      mesh.positions.resize(triples.size());
      builder.add(idx, face);
      ++faces;
    }
    // Everything else (o, g, s, usemtl, mtllib, l, p, ...) is read past.
  }
  mesh.positions.resize(triples.size());
  if (any_normal) mesh.normals.assign(triples.size(), glm::vec3(0.0f));  // zero: "missing"
  if (any_uv) mesh.uvs.assign(triples.size(), glm::vec2(0.0f));
  for (size_t i = 0; i < triples.size(); ++i) {
    const auto [p, t, n] = triples[i];
    mesh.positions[i] = v[size_t(p)];
    if (any_uv && t >= 0) mesh.uvs[i] = vt[size_t(t)];
    if (any_normal && n >= 0) mesh.normals[i] = vn[size_t(n)];
  }
  builder.finish();
  return mesh;
}

}  // namespace trillium::pipeline::detail
