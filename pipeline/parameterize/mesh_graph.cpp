#include "pipeline/parameterize/mesh_graph.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace trillium::pipeline::parameterize {

MeshGraph build_mesh_graph(const TriangleMesh& mesh) {
  const size_t nv = mesh.vertex_count();
  const size_t nf = mesh.triangles.size();
  if (nf == 0) throw std::invalid_argument(fmt::format("{}: no faces", mesh.name));
  MeshGraph g;
  g.position.resize(nv);
  for (size_t v = 0; v < nv; ++v) g.position[v] = glm::dvec3(mesh.positions[v]);
  g.corners.resize(nf);
  g.normal.resize(nf);
  g.centroid.resize(nf);
  g.area.resize(nf);
  for (size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = mesh.triangles[f][k];
      if (v >= nv)
        throw std::invalid_argument(
            fmt::format("{}: face {}: vertex index {} >= vertex count {}", mesh.name, f, v, nv));
      g.corners[f][k] = v;
    }
    const glm::dvec3& a = g.position[g.corners[f][0]];
    const glm::dvec3& b = g.position[g.corners[f][1]];
    const glm::dvec3& c = g.position[g.corners[f][2]];
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    if (!(len > 0.0) || !std::isfinite(len))
      throw std::invalid_argument(
          fmt::format("{}: face {}: zero-area or non-finite triangle (the importer drops these)",
                      mesh.name, f));
    g.normal[f] = n / len;
    g.area[f] = 0.5 * len;
    g.centroid[f] = (a + b + c) / 3.0;
  }

  // Vertex -> faces (CSR, faces increasing).
  g.vertex_face_offsets.assign(nv + 1, 0);
  for (const auto& c : g.corners)
    for (uint32_t v : c) ++g.vertex_face_offsets[v + 1];
  for (size_t v = 0; v < nv; ++v) g.vertex_face_offsets[v + 1] += g.vertex_face_offsets[v];
  g.vertex_face_list.resize(g.vertex_face_offsets[nv]);
  {
    std::vector<uint32_t> fill(g.vertex_face_offsets.begin(), g.vertex_face_offsets.end() - 1);
    for (size_t f = 0; f < nf; ++f)
      for (uint32_t v : g.corners[f]) g.vertex_face_list[fill[v]++] = static_cast<uint32_t>(f);
  }

  // Edge adjacency: sort the directed edges by their undirected key; an edge is manifold when
  // exactly two faces use it, in opposite directions.
  struct HalfEdge {
    uint32_t lo, hi, face;
    uint8_t k, forward;
  };
  std::vector<HalfEdge> edges;
  edges.reserve(3 * nf);
  for (size_t f = 0; f < nf; ++f) {
    for (uint8_t k = 0; k < 3; ++k) {
      const uint32_t a = g.corners[f][k], b = g.corners[f][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<uint32_t>(f), k,
                       static_cast<uint8_t>(a < b)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    if (x.lo != y.lo) return x.lo < y.lo;
    if (x.hi != y.hi) return x.hi < y.hi;
    return x.face != y.face ? x.face < y.face : x.k < y.k;
  });
  g.neighbour.assign(nf, {kNone, kNone, kNone});
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    if (j - i == 2 && edges[i].forward != edges[i + 1].forward &&
        edges[i].face != edges[i + 1].face) {
      g.neighbour[edges[i].face][edges[i].k] = edges[i + 1].face;
      g.neighbour[edges[i + 1].face][edges[i + 1].k] = edges[i].face;
    }
    i = j;
  }
  return g;
}

}  // namespace trillium::pipeline::parameterize
