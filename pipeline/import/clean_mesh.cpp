// Welding, degenerate and duplicate removal, normal repair (contract in scene_import.h).
// Deterministic: every step visits vertices and faces in index order, and a welded vertex takes
// the attributes of its lowest-index member.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include <glm/geometric.hpp>

#include "pipeline/import/mesh_readers.h"
#include "pipeline/import/scene_import.h"

namespace trillium::pipeline {
namespace {

constexpr double kWeldPosition = 1e-6;  // of the bounding-box diagonal
constexpr float kWeldNormal = 1e-4f;
constexpr float kWeldUv = 1e-6f;
constexpr double kZeroArea = 1e-14;  // of the diagonal squared

struct CellHash {
  size_t operator()(const std::array<int64_t, 3>& c) const {
    uint64_t h = 1469598103934665603ull;
    for (int64_t v : c) h = (h ^ uint64_t(v)) * 1099511628211ull;
    return size_t(h);
  }
};

struct FaceHash {
  size_t operator()(const std::array<uint32_t, 3>& f) const {
    return size_t((uint64_t(f[0]) * 73856093u) ^ (uint64_t(f[1]) * 19349663u) ^
                  (uint64_t(f[2]) * 83492791u));
  }
};

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

void clean_mesh(TriangleMesh& mesh, ImportReport::Entry& entry) {
  const size_t n = mesh.positions.size();
  if (entry.mesh.empty()) entry.mesh = mesh.name;
  entry.vertices_in = n;
  entry.faces_in = mesh.triangles.size();
  auto check_size = [&](size_t size, const char* what) {
    if (size != 0 && size != n) {
      detail::fail(mesh.name, "",
                   std::string(what) + " count " + std::to_string(size) +
                       " differs from the vertex count " + std::to_string(n));
    }
  };
  check_size(mesh.normals.size(), "normal");
  check_size(mesh.uvs.size(), "uv");
  check_size(mesh.tangents.size(), "tangent");
  if (!mesh.source_face.empty() && mesh.source_face.size() != mesh.triangles.size()) {
    detail::fail(mesh.name, "", "source_face count differs from the triangle count");
  }
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (size_t i = 0; i < n; ++i) {
    if (!finite(mesh.positions[i]))
      detail::fail(mesh.name, "vertex " + std::to_string(i), "position is not finite");
    lo = glm::min(lo, glm::dvec3(mesh.positions[i]));
    hi = glm::max(hi, glm::dvec3(mesh.positions[i]));
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      if (mesh.triangles[t][k] >= n) {
        detail::fail(mesh.name, "face " + std::to_string(t),
                     "vertex index " + std::to_string(mesh.triangles[t][k]) + " out of range (" +
                         std::to_string(n) + " vertices)");
      }
    }
  }
  const double diag = n ? glm::length(hi - lo) : 0.0;
  const double eps = kWeldPosition * diag;

  // 1. Weld: a vertex joins the first earlier representative within eps whose attributes match.
  std::vector<uint32_t> rep(n);
  if (eps > 0) {
    std::unordered_map<std::array<int64_t, 3>, std::vector<uint32_t>, CellHash> grid;
    grid.reserve(n);
    auto attributes_match = [&](size_t a, size_t b) {
      if (!mesh.normals.empty() && glm::length(mesh.normals[a] - mesh.normals[b]) > kWeldNormal)
        return false;
      if (!mesh.uvs.empty() && glm::length(mesh.uvs[a] - mesh.uvs[b]) > kWeldUv) return false;
      if (!mesh.tangents.empty() && glm::length(mesh.tangents[a] - mesh.tangents[b]) > kWeldNormal)
        return false;
      return true;
    };
    for (size_t i = 0; i < n; ++i) {
      const glm::dvec3 p(mesh.positions[i]);
      const std::array<int64_t, 3> cell = {int64_t(std::floor((p.x - lo.x) / eps)),
                                           int64_t(std::floor((p.y - lo.y) / eps)),
                                           int64_t(std::floor((p.z - lo.z) / eps))};
      int64_t found = -1;
      for (int dx = -1; dx <= 1 && found < 0; ++dx) {
        for (int dy = -1; dy <= 1 && found < 0; ++dy) {
          for (int dz = -1; dz <= 1 && found < 0; ++dz) {
            auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (it == grid.end()) continue;
            for (uint32_t j : it->second) {
              if (glm::length(p - glm::dvec3(mesh.positions[j])) <= eps && attributes_match(i, j)) {
                if (found < 0 || j < found) found = j;
              }
            }
          }
        }
      }
      if (found >= 0) {
        rep[i] = uint32_t(found);
      } else {
        rep[i] = uint32_t(i);
        grid[cell].push_back(uint32_t(i));
      }
    }
  } else {
    for (size_t i = 0; i < n; ++i) rep[i] = uint32_t(i);  // a single point: every face degenerates
  }

  // 2. Faces: remap, then drop zero-area and duplicate ones.
  std::vector<glm::uvec3> faces;
  std::vector<uint32_t> source;
  faces.reserve(mesh.triangles.size());
  std::unordered_set<std::array<uint32_t, 3>, FaceHash> seen;
  seen.reserve(mesh.triangles.size());
  const double zero_area = kZeroArea * diag * diag;
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 f(rep[mesh.triangles[t][0]], rep[mesh.triangles[t][1]],
                       rep[mesh.triangles[t][2]]);
    const glm::dvec3 a(mesh.positions[f[0]]), b(mesh.positions[f[1]]), c(mesh.positions[f[2]]);
    const double area = 0.5 * glm::length(glm::cross(b - a, c - a));
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2] || !(area > zero_area)) {
      ++entry.degenerate_faces;
      continue;
    }
    std::array<uint32_t, 3> key = {f[0], f[1], f[2]};
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++entry.duplicate_faces;
      continue;
    }
    faces.push_back(f);
    if (!mesh.source_face.empty()) source.push_back(mesh.source_face[t]);
  }
  if (faces.empty()) {
    detail::fail(mesh.name, "",
                 "the mesh is empty: no face is left after dropping " +
                     std::to_string(entry.degenerate_faces) + " zero-area and " +
                     std::to_string(entry.duplicate_faces) + " duplicate faces");
  }

  // 3. Compact: keep the used representatives, in index order.
  std::vector<uint32_t> new_index(n, UINT32_MAX);
  for (const glm::uvec3& f : faces) {
    for (int k = 0; k < 3; ++k) new_index[f[k]] = 0;
  }
  uint32_t count = 0;
  std::vector<uint32_t> old_of;
  for (size_t i = 0; i < n; ++i) {
    if (new_index[i] == 0) {
      new_index[i] = count++;
      old_of.push_back(uint32_t(i));
    }
  }
  auto gather = [&](auto& attr) {
    if (attr.empty()) return;
    std::remove_reference_t<decltype(attr)> out(count);
    for (uint32_t k = 0; k < count; ++k) out[k] = attr[old_of[k]];
    attr.swap(out);
  };
  gather(mesh.positions);
  gather(mesh.normals);
  gather(mesh.uvs);
  gather(mesh.tangents);
  for (glm::uvec3& f : faces) f = glm::uvec3(new_index[f[0]], new_index[f[1]], new_index[f[2]]);
  mesh.triangles.swap(faces);
  mesh.source_face.swap(source);

  // 4. Normals: area-weighted face normals where missing or invalid; the largest adjacent face's
  //    normal where the weighted sum cancels (a vertex on a knife edge).
  std::vector<glm::dvec3> sum(count, glm::dvec3(0.0));
  std::vector<glm::dvec3> largest(count, glm::dvec3(0.0));
  for (const glm::uvec3& f : mesh.triangles) {
    const glm::dvec3 a(mesh.positions[f[0]]), b(mesh.positions[f[1]]), c(mesh.positions[f[2]]);
    const glm::dvec3 w = glm::cross(b - a, c - a);  // 2 area * unit normal
    for (int k = 0; k < 3; ++k) {
      sum[f[k]] += w;
      if (glm::dot(w, w) > glm::dot(largest[f[k]], largest[f[k]])) largest[f[k]] = w;
    }
  }
  auto generated = [&](uint32_t v) {
    const glm::dvec3 s =
        glm::length(sum[v]) > 1e-12 * glm::length(largest[v]) ? sum[v] : largest[v];
    return glm::vec3(glm::normalize(s));
  };
  if (mesh.normals.empty()) {
    mesh.normals.resize(count);
    for (uint32_t v = 0; v < count; ++v) mesh.normals[v] = generated(v);
    entry.normals_generated = true;
  } else {
    for (uint32_t v = 0; v < count; ++v) {
      const glm::vec3 nv = mesh.normals[v];
      const float len = finite(nv) ? glm::length(nv) : 0.0f;
      if (!(len > 1e-6f) || !std::isfinite(len)) {
        mesh.normals[v] = generated(v);
        ++entry.normals_repaired;
      } else {
        mesh.normals[v] = nv / len;
      }
    }
  }
  for (glm::vec4& t : mesh.tangents) {
    const float len = glm::length(glm::vec3(t));
    if (len > 0 && std::isfinite(len)) t = glm::vec4(glm::vec3(t) / len, t.w < 0 ? -1.0f : 1.0f);
  }
  entry.vertices_out = count;
  entry.faces_out = mesh.triangles.size();
}

}  // namespace trillium::pipeline
