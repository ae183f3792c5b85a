#include "pipeline/subdivide/control_cage.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace trillium::pipeline::subdivide {
namespace {

struct BitsKey {
  std::array<uint32_t, 8> bits{};
  bool operator==(const BitsKey&) const = default;
};

struct BitsKeyHash {
  size_t operator()(const BitsKey& k) const {
    uint64_t h = 0x9e3779b97f4a7c15ull;
    for (uint32_t b : k.bits) h = (h ^ b) * 0x100000001b3ull;
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

// +0 and -0 compare equal as floats but not as bits; weld them as the importer would.
uint32_t float_bits(float f) {
  return std::bit_cast<uint32_t>(f == 0.0f ? 0.0f : f);
}

[[noreturn]] void fail(const TriangleMesh& mesh, size_t face, const std::string& what) {
  throw std::invalid_argument(fmt::format("{}: face {}: {}", mesh.name, face, what));
}

// The shared edge of two cage triangles (p -> q in a, q -> p in b) as a quad (q, o_a, p, o_b), or
// nothing when they do not share exactly such an edge with four distinct corners. corner_of[k]:
// which triangle corner quad corner k came from (0..2 in a, 3..5 in b).
bool pair_into_quad(const std::array<int, 3>& a, const std::array<int, 3>& b,
                    std::array<int, 4>& quad, std::array<int, 4>& corner_of) {
  for (int i = 0; i < 3; ++i) {
    const int p = a[i], q = a[(i + 1) % 3], oa = a[(i + 2) % 3];
    for (int j = 0; j < 3; ++j) {
      if (b[j] != q || b[(j + 1) % 3] != p) continue;
      const int ob = b[(j + 2) % 3];
      if (ob == oa || ob == p || ob == q) return false;
      quad = {q, oa, p, ob};
      corner_of = {(i + 1) % 3, (i + 2) % 3, i, 3 + (j + 2) % 3};
      return true;
    }
  }
  return false;
}

// The boundary loop of k triangles (cage corners `tri`, mesh corners `mesh_tri`) that triangulate
// one polygon: k + 2 distinct corners, counter-clockwise like the triangles. False when they do
// not form a disc (an edge used twice in one direction, several loops, a repeated corner).
bool boundary_loop(std::span<const std::array<int, 3>> tri, std::span<const glm::uvec3> mesh_tri,
                   std::vector<int>& loop, std::vector<uint32_t>& mesh_loop) {
  struct Edge {
    int from, to;
    uint32_t mesh_from;
  };
  std::vector<Edge> boundary;
  for (size_t t = 0; t < tri.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int p = tri[t][k], q = tri[t][(k + 1) % 3];
      bool interior = false;
      for (size_t u = 0; u < tri.size() && !interior; ++u) {
        for (int j = 0; j < 3; ++j) {
          if (tri[u][j] == q && tri[u][(j + 1) % 3] == p) interior = true;
          if (u != t && tri[u][j] == p && tri[u][(j + 1) % 3] == q) return false;
        }
      }
      if (!interior) boundary.push_back({p, q, mesh_tri[t][k]});
    }
  }
  const size_t n = tri.size() + 2;
  if (boundary.size() != n) return false;
  loop.clear();
  mesh_loop.clear();
  size_t at = 0;
  for (size_t step = 0; step < n; ++step) {
    loop.push_back(boundary[at].from);
    mesh_loop.push_back(boundary[at].mesh_from);
    const int next = boundary[at].to;
    size_t found = n;
    for (size_t e = 0; e < n; ++e)
      if (boundary[e].from == next) found = found == n ? e : n + 1;  // must be unique
    if (found >= n) return false;
    at = found;
  }
  if (boundary[at].from != loop.front()) return false;
  std::vector<int> sorted = loop;
  std::sort(sorted.begin(), sorted.end());
  return std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end();
}

}  // namespace

size_t ControlCage::polygon_count() const {
  size_t n = 0;
  for (int s : face_sizes) n += s > 3;
  return n;
}

ControlCage build_control_cage(const TriangleMesh& mesh) {
  const std::vector<uint32_t>& source_faces = mesh.source_face;
  const size_t nv = mesh.vertex_count();
  const bool has_uv = !mesh.uvs.empty();
  const bool has_tangent = !mesh.tangents.empty();
  if (has_uv && mesh.uvs.size() != nv)
    throw std::invalid_argument(
        fmt::format("{}: {} uvs for {} vertices", mesh.name, mesh.uvs.size(), nv));
  if (has_tangent && mesh.tangents.size() != nv)
    throw std::invalid_argument(
        fmt::format("{}: {} tangents for {} vertices", mesh.name, mesh.tangents.size(), nv));
  if (!source_faces.empty() && source_faces.size() != mesh.triangles.size())
    throw std::invalid_argument(fmt::format("{}: {} source_face entries for {} triangles",
                                            mesh.name, source_faces.size(), mesh.triangles.size()));

  std::vector<char> referenced(nv, 0);
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[f][k];
      if (v >= nv) fail(mesh, f, fmt::format("vertex index {} >= vertex count {}", v, nv));
      referenced[v] = 1;
    }
  }

  ControlCage cage;
  // Cage vertex per position, welded within kWeldTolerance of the bounding-box diagonal (the
  // importer's own position tolerance: seam copies of a vertex that an exporter wrote a rounding
  // apart still meet). Mesh vertices go in index order and join the lowest-numbered cage vertex
  // within the tolerance, so the result does not depend on hashing.
  std::vector<int> cage_vertex(nv, -1);
  {
    glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    for (size_t v = 0; v < nv; ++v) {
      if (!referenced[v]) continue;
      const glm::vec3& p = mesh.positions[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw std::invalid_argument(
            fmt::format("{}: vertex {}: non-finite position", mesh.name, v));
      lo = glm::min(lo, glm::dvec3(p));
      hi = glm::max(hi, glm::dvec3(p));
    }
    const double diagonal = glm::length(hi - lo);
    const double tol = diagonal > 0.0 ? kWeldTolerance * diagonal : 1.0;
    using Cell = std::array<int64_t, 3>;
    struct CellHash {
      size_t operator()(const Cell& c) const {
        return static_cast<size_t>((c[0] * 73856093) ^ (c[1] * 19349663) ^ (c[2] * 83492791));
      }
    };
    std::unordered_map<Cell, std::vector<int>, CellHash> grid;
    grid.reserve(nv);
    auto cell_of = [&](const glm::dvec3& p) {
      return Cell{static_cast<int64_t>(std::floor((p.x - lo.x) / tol)),
                  static_cast<int64_t>(std::floor((p.y - lo.y) / tol)),
                  static_cast<int64_t>(std::floor((p.z - lo.z) / tol))};
    };
    for (size_t v = 0; v < nv; ++v) {
      if (!referenced[v]) continue;
      const glm::dvec3 p(mesh.positions[v]);
      const Cell c = cell_of(p);
      int found = -1;
      for (int64_t dz = -1; dz <= 1; ++dz)
        for (int64_t dy = -1; dy <= 1; ++dy)
          for (int64_t dx = -1; dx <= 1; ++dx) {
            const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
            if (it == grid.end()) continue;
            for (int k : it->second)
              if ((found < 0 || k < found) && glm::distance(cage.positions[k], p) <= tol) found = k;
          }
      if (found < 0) {
        found = static_cast<int>(cage.positions.size());
        cage.positions.push_back(p);
        grid[c].push_back(found);
      }
      cage_vertex[v] = found;
    }
  }

  // Face-varying value per distinct (cage vertex, uv, tangent), numbered by mesh vertex order.
  std::vector<int> value_of(nv, -1);
  if (has_uv || has_tangent) {
    std::unordered_map<BitsKey, int, BitsKeyHash> by_value;
    by_value.reserve(nv);
    for (size_t v = 0; v < nv; ++v) {
      if (!referenced[v]) continue;
      BitsKey key;
      key.bits[0] = static_cast<uint32_t>(cage_vertex[v]);
      if (has_uv) {
        key.bits[1] = float_bits(mesh.uvs[v].x);
        key.bits[2] = float_bits(mesh.uvs[v].y);
      }
      if (has_tangent) {
        for (int k = 0; k < 4; ++k) key.bits[3 + k] = float_bits(mesh.tangents[v][k]);
      }
      auto [it, inserted] = by_value.try_emplace(key, static_cast<int>(cage.value_source.size()));
      if (inserted) cage.value_source.push_back(static_cast<uint32_t>(v));
      value_of[v] = it->second;
    }
  }

  auto corners = [&](size_t t) {
    const glm::uvec3& tri = mesh.triangles[t];
    return std::array<int, 3>{cage_vertex[tri[0]], cage_vertex[tri[1]], cage_vertex[tri[2]]};
  };
  auto collapsed = [&](size_t t) {
    const std::array<int, 3> c = corners(t);
    return c[0] == c[1] || c[1] == c[2] || c[2] == c[0];
  };
  auto add_face = [&](std::span<const int> verts, std::span<const uint32_t> mesh_verts) {
    cage.face_sizes.push_back(static_cast<int>(verts.size()));
    cage.face_offsets.push_back(static_cast<int>(cage.face_vertices.size()));
    for (size_t k = 0; k < verts.size(); ++k) {
      cage.face_vertices.push_back(verts[k]);
      if (!cage.value_source.empty()) cage.face_values.push_back(value_of[mesh_verts[k]]);
    }
  };
  auto add_triangle = [&](size_t t) {
    if (collapsed(t)) {
      ++cage.collapsed_faces;
      return;
    }
    const std::array<int, 3> c = corners(t);
    const glm::uvec3& m = mesh.triangles[t];
    const std::array<uint32_t, 3> mv = {m[0], m[1], m[2]};
    add_face(c, mv);
  };

  const size_t nt = mesh.triangles.size();
  std::vector<std::array<int, 3>> group;
  std::vector<int> loop;
  std::vector<uint32_t> mesh_loop;
  for (size_t t = 0; t < nt;) {
    if (!mesh.quads_source) {
      add_triangle(t++);
    } else if (!source_faces.empty()) {
      size_t end = t + 1;
      while (end < nt && source_faces[end] == source_faces[t]) ++end;
      group.clear();
      bool intact = true;
      for (size_t u = t; u < end; ++u) {
        group.push_back(corners(u));
        intact = intact && !collapsed(u);
      }
      if (end - t > 1 && intact &&
          boundary_loop(group, std::span(mesh.triangles).subspan(t, end - t), loop, mesh_loop)) {
        add_face(loop, mesh_loop);
      } else {
        for (size_t u = t; u < end; ++u) add_triangle(u);
      }
      t = end;
    } else {
      std::array<int, 4> quad, corner_of;
      if (t + 1 < nt && !collapsed(t) && !collapsed(t + 1) &&
          pair_into_quad(corners(t), corners(t + 1), quad, corner_of)) {
        const glm::uvec3 &ta = mesh.triangles[t], &tb = mesh.triangles[t + 1];
        std::array<uint32_t, 4> mv;
        for (int k = 0; k < 4; ++k)
          mv[k] = corner_of[k] < 3 ? ta[corner_of[k]] : tb[corner_of[k] - 3];
        add_face(quad, mv);
        t += 2;
      } else {
        add_triangle(t++);
      }
    }
  }
  if (cage.face_count() == 0)
    throw std::invalid_argument(
        fmt::format("{}: no faces left after the position weld", mesh.name));
  return cage;
}

}  // namespace trillium::pipeline::subdivide
