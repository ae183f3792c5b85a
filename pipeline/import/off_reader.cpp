// Geomview OFF: "[ST][C][N]OFF", then "vertices faces edges", then one vertex per line
// (x y z [nx ny nz] [colour] [s t]) and one face per line (n i_1 .. i_n [colour]). Comments run
// from '#' to the end of a line; the counts may share the header's line. Colours are read past
// and dropped. Line-based, because colours make the number of values per line vary.
#include <cctype>
#include <charconv>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "pipeline/import/mesh_readers.h"

namespace trillium::pipeline::detail {
namespace {

struct Lines {
  std::ifstream in;
  size_t number = 0;
  // Next line with something on it (comments removed), split on whitespace; false at the end.
  bool next(std::vector<std::string_view>& tokens, std::string& storage) {
    tokens.clear();
    while (std::getline(in, storage)) {
      ++number;
      if (const size_t hash = storage.find('#'); hash != std::string::npos) storage.resize(hash);
      std::string_view s(storage);
      size_t i = 0;
      while (i < s.size()) {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
        size_t j = i;
        while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
        if (j > i) tokens.push_back(s.substr(i, j - i));
        i = j;
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
};

template <class T>
bool parse(std::string_view s, T& out) {
  if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);  // from_chars takes no '+'
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

TriangleMesh read_off(const std::filesystem::path& file) {
  Lines lines{std::ifstream(file), 0};
  if (!lines.in) fail(file, "", "cannot open the file");
  std::vector<std::string_view> tok;
  std::string storage;
  if (!lines.next(tok, storage)) fail(file, "", "empty file");
  const auto line = [&] { return "line " + std::to_string(lines.number); };

  // Header keyword: [ST][C][N][4][n]OFF.
  std::string_view key = tok[0];
  const bool has_st = key.starts_with("ST");
  if (has_st) key.remove_prefix(2);
  const bool has_colour = key.starts_with("C");
  if (has_colour) key.remove_prefix(1);
  const bool has_normal = key.starts_with("N");
  if (has_normal) key.remove_prefix(1);
  if (key.starts_with("4") || key.starts_with("n")) {
    fail(file, line(), "'" + std::string(tok[0]) + "': only 3-D OFF is supported");
  }
  if (key != "OFF") fail(file, line(), "not an OFF file (header '" + std::string(tok[0]) + "')");
  if (tok.size() > 1 && tok[1] == "BINARY") fail(file, line(), "binary OFF is not supported");

  // Counts, on the header line or the next one.
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  std::string count_storage;
  if (counts.empty()) {
    if (!lines.next(tok, count_storage)) fail(file, line(), "missing vertex and face counts");
    counts = tok;
  }
  size_t nv = 0, nf = 0;
  if (counts.size() < 2 || !parse(counts[0], nv) || !parse(counts[1], nf)) {
    fail(file, line(), "expected 'vertices faces edges' counts");
  }

  TriangleMesh mesh;
  mesh.name = file.string();
  mesh.positions.reserve(nv);
  if (has_normal) mesh.normals.reserve(nv);
  if (has_st) mesh.uvs.reserve(nv);
  const size_t needed = 3 + (has_normal ? 3 : 0) + (has_st ? 2 : 0);
  for (size_t v = 0; v < nv; ++v) {
    if (!lines.next(tok, storage)) {
      fail(file, "vertex " + std::to_string(v),
           "unexpected end of file (" + std::to_string(nv) + " vertices announced)");
    }
    float x[8];
    if (tok.size() < needed) {
      fail(file, "vertex " + std::to_string(v) + " (" + line() + ")",
           "expected " + std::to_string(needed) + " values, got " + std::to_string(tok.size()));
    }
    for (size_t k = 0; k < 3 + (has_normal ? 3 : 0); ++k) {
      if (!parse(tok[k], x[k])) {
        fail(file, "vertex " + std::to_string(v) + " (" + line() + ")",
             "not a number: '" + std::string(tok[k]) + "'");
      }
    }
    mesh.positions.push_back({x[0], x[1], x[2]});
    if (has_normal) mesh.normals.push_back({x[3], x[4], x[5]});
    if (has_st) {
      float s = 0, t = 0;
      if (!parse(tok[tok.size() - 2], s) || !parse(tok[tok.size() - 1], t)) {
        fail(file, "vertex " + std::to_string(v) + " (" + line() + ")", "bad texture coordinates");
      }
      mesh.uvs.push_back({s, 1.0f - t});  // OpenGL's t up the image; glTF's v down
    }
  }

  PolygonBuilder builder(mesh, file);
  std::vector<int64_t> idx;
  for (size_t f = 0; f < nf; ++f) {
    const std::string where = "face " + std::to_string(f);
    if (!lines.next(tok, storage)) {
      fail(file, where, "unexpected end of file (" + std::to_string(nf) + " faces announced)");
    }
    size_t n = 0;
    if (!parse(tok[0], n))
      fail(file, where + " (" + line() + ")",
           "expected a vertex count, got '" + std::string(tok[0]) + "'");
    if (tok.size() < n + 1) {
      fail(file, where + " (" + line() + ")",
           "expected " + std::to_string(n) + " vertex indices, got " +
               std::to_string(tok.size() - 1));
    }
    idx.resize(n);
    for (size_t k = 0; k < n; ++k) {
      if (!parse(tok[k + 1], idx[k])) {
        fail(file, where + " (" + line() + ")", "not an index: '" + std::string(tok[k + 1]) + "'");
      }
      if (idx[k] < 0 || size_t(idx[k]) >= nv) {
        fail(file, where,
             "vertex index " + std::to_string(idx[k]) + " out of range (" + std::to_string(nv) +
                 " vertices)");
      }
    }
    builder.add(idx, where);
  }
  builder.finish();
  return mesh;
}

}  // namespace trillium::pipeline::detail
