#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/parameterize/atlas_internal.h"
#include "pipeline/parameterize/geometry2d.h"
#include "pipeline/parameterize/packer.h"

namespace trillium::pipeline::parameterize {
namespace {

glm::dvec2 turn(int r, const glm::dvec2& q, int w, int h) {
  switch (r) {
    case 0:
      return q;
    case 1:
      return {h - q.y, q.x};
    case 2:
      return {w - q.x, h - q.y};
    default:
      return {q.y, w - q.x};
  }
}

struct ChartTexels {
  std::vector<uint32_t> texel, face;
  std::vector<glm::dvec3> bary;
  std::vector<uint8_t> covered;
};

// Owners of a chart's claimed texels, in the footprint's row-major order.
ChartTexels chart_texels(const ChartLayout& L, uint32_t c, double s, const Footprint& fp,
                         const ChartPlacement& pl, int width, int height) {
  const size_t n = static_cast<size_t>(fp.w) * fp.h;
  std::vector<double> best(n, std::numeric_limits<double>::infinity());
  std::vector<uint32_t> owner(n, kNone);
  std::vector<glm::dvec3> weights(n);
  // The nearest face of a claimed texel is within sqrt(2) kReach of its centre (some face is
  // within Chebyshev distance kReach), so each face only needs its box grown by that.
  const double grow = 1.5;
  for (uint32_t i = L.face_offsets[c]; i < L.face_offsets[c + 1]; ++i) {
    const uint32_t f = L.faces[i];
    const Tri2 t = face_in_texels(L, f, s);
    const Box2 b = bounds(t);
    const int x0 = std::max(0, static_cast<int>(std::floor(b.lo.x - grow - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor(b.lo.y - grow - 0.5)));
    const int x1 = std::min(fp.w - 1, static_cast<int>(std::ceil(b.hi.x + grow - 0.5)));
    const int y1 = std::min(fp.h - 1, static_cast<int>(std::ceil(b.hi.y + grow - 0.5)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const size_t k = static_cast<size_t>(y) * fp.w + x;
        if (!fp.bits[k] || best[k] == 0.0) continue;
        const glm::dvec2 centre(x + 0.5, y + 0.5);
        double d;
        glm::dvec3 w;
        if (contains(t, centre)) {
          d = 0.0;
          w = glm::max(barycentric(t, centre), glm::dvec3(0.0));
          w /= w.x + w.y + w.z;
        } else {
          w = closest_barycentric(t, centre, &d);
        }
        if (d < best[k]) {
          best[k] = d;
          owner[k] = f;
          weights[k] = w;
        }
      }
    }
  }
  ChartTexels out;
  for (int y = 0; y < fp.h; ++y) {
    for (int x = 0; x < fp.w; ++x) {
      const size_t k = static_cast<size_t>(y) * fp.w + x;
      if (!fp.bits[k]) continue;
      if (owner[k] == kNone)
        throw std::logic_error(
            fmt::format("chart {}: claimed texel ({}, {}) has no face", c, x, y));
      const int cx = x - pl.crop_x, cy = y - pl.crop_y;
      if (cx < 0 || cy < 0 || cx >= pl.w || cy >= pl.h)
        throw std::logic_error(fmt::format("chart {}: texel ({}, {}) outside its crop", c, x, y));
      const TurnedTexel t = turned_texel(cx, cy, pl.w, pl.h, pl.rotation);
      const glm::ivec2 a = glm::ivec2(pl.x + t.x, pl.y + t.y);
      if (a.x < 0 || a.y < 0 || a.x >= width || a.y >= height)
        throw std::logic_error(fmt::format("chart {}: texel ({}, {}) outside the {}x{} atlas", c,
                                           a.x, a.y, width, height));
      out.texel.push_back(static_cast<uint32_t>(a.y) * static_cast<uint32_t>(width) +
                          static_cast<uint32_t>(a.x));
      out.face.push_back(owner[k]);
      out.bary.push_back(weights[k]);
      out.covered.push_back(best[k] == 0.0);
    }
  }
  return out;
}

}  // namespace

Atlas assemble_atlas(const TriangleMesh& mesh, const std::vector<glm::vec3>& normals,
                     const MeshGraph& g, const ChartLayout& L, double s, int width, int height,
                     const std::vector<const Footprint*>& footprints,
                     const std::vector<ChartPlacement>& placements, tbb::task_arena& arena) {
  const uint32_t nc = L.chart_count();
  const size_t nf = g.face_count();
  Atlas A;
  A.width = static_cast<uint32_t>(width);
  A.height = static_cast<uint32_t>(height);
  A.texels_per_metre = s;

  // The split mesh.
  const size_t nv = L.source_vertex.size();
  A.source_vertex = L.source_vertex;
  A.mesh.name = mesh.name;
  A.mesh.material = mesh.material;
  A.mesh.subdivision = mesh.subdivision;
  A.mesh.is_ground = mesh.is_ground;
  A.mesh.quads_source = mesh.quads_source;
  A.mesh.positions.resize(nv);
  A.mesh.normals.resize(nv);
  if (mesh.uvs.size() == mesh.vertex_count()) A.mesh.uvs.resize(nv);
  if (mesh.tangents.size() == mesh.vertex_count()) A.mesh.tangents.resize(nv);
  A.atlas_uv.resize(nv);
  A.frame_tangent.resize(nv);
  for (size_t i = 0; i < nv; ++i) {
    const uint32_t src = L.source_vertex[i];
    const uint32_t c = L.vertex_chart[i];
    A.mesh.positions[i] = mesh.positions[src];
    A.mesh.normals[i] = normals[src];
    if (!A.mesh.uvs.empty()) A.mesh.uvs[i] = mesh.uvs[src];
    if (!A.mesh.tangents.empty()) A.mesh.tangents[i] = mesh.tangents[src];
    A.frame_tangent[i] = glm::vec3(L.tangent[c]);
    const ChartPlacement& pl = placements[c];
    const glm::dvec2 q = s * L.local[i] + glm::dvec2(kPad) - glm::dvec2(pl.crop_x, pl.crop_y);
    const glm::dvec2 a = glm::dvec2(pl.x, pl.y) + turn(pl.rotation, q, pl.w, pl.h);
    A.atlas_uv[i] = glm::vec2(a / glm::dvec2(width, height));
  }
  A.mesh.triangles.resize(nf);
  for (size_t f = 0; f < nf; ++f)
    A.mesh.triangles[f] = {L.face_vertices[f][0], L.face_vertices[f][1], L.face_vertices[f][2]};
  A.face_chart.resize(nf);
  for (uint32_t c = 0; c < nc; ++c)
    for (uint32_t i = L.face_offsets[c]; i < L.face_offsets[c + 1]; ++i)
      A.face_chart[L.faces[i]] = c;

  // Texels of every chart.
  std::vector<ChartTexels> ct(nc);
  arena.execute([&] {
    tbb::parallel_for(uint32_t{0}, nc, [&](uint32_t c) {
      ct[c] = chart_texels(L, c, s, *footprints[c], placements[c], width, height);
    });
  });
  const size_t ntex = static_cast<size_t>(width) * height;
  std::vector<uint32_t> chart_of(ntex, kNoChart);
  for (uint32_t c = 0; c < nc; ++c) {
    for (uint32_t t : ct[c].texel) {
      if (chart_of[t] != kNoChart)
        throw std::logic_error(fmt::format("texel ({}, {}) claimed by charts {} and {}", t % width,
                                           t / width, chart_of[t], c));
      chart_of[t] = c;
    }
  }
  A.texel_sample.assign(ntex, kNoSample);
  uint32_t count = 0;
  for (size_t t = 0; t < ntex; ++t)
    if (chart_of[t] != kNoChart) A.texel_sample[t] = count++;
  A.samples.resize(count);
  arena.execute([&] {
    tbb::parallel_for(uint32_t{0}, nc, [&](uint32_t c) {
      const ChartTexels& T = ct[c];
      const glm::dvec3 tangent = L.tangent[c];
      for (size_t j = 0; j < T.texel.size(); ++j) {
        TexelSample& smp = A.samples[A.texel_sample[T.texel[j]]];
        const uint32_t f = T.face[j];
        const glm::dvec3& w = T.bary[j];
        smp.texel = T.texel[j];
        smp.chart = c;
        smp.face = f;
        smp.kind = T.covered[j] ? TexelKind::kCovered : TexelKind::kGutter;
        smp.barycentric = glm::vec3(w);
        glm::dvec3 p(0.0), n(0.0);
        for (int k = 0; k < 3; ++k) {
          const uint32_t src = g.corners[f][k];
          p += w[k] * g.position[src];
          n += w[k] * glm::dvec3(normals[src]);
        }
        if (!(glm::length(n) > 1e-12)) n = g.normal[f];
        smp.position = glm::vec3(p);
        smp.geometric_normal = glm::vec3(g.normal[f]);
        const conventions::LocalFrame fr =
            conventions::make_local_frame(glm::normalize(n), tangent);
        smp.frame = {glm::vec3(fr.t), glm::vec3(fr.b), glm::vec3(fr.n)};
      }
    });
  });

  // Charts and texel statistics.
  A.charts.resize(nc);
  std::vector<char> face_covered(nf, 0);
  for (uint32_t c = 0; c < nc; ++c) {
    Chart& ch = A.charts[c];
    ch.axis = glm::vec3(L.axis[c]);
    ch.frame_tangent = glm::vec3(L.tangent[c]);
    ch.faces = static_cast<uint32_t>(L.chart_face_count(c));
    for (uint32_t i = L.face_offsets[c]; i < L.face_offsets[c + 1]; ++i)
      ch.area += g.area[L.faces[i]];
    ch.rotation = placements[c].rotation;
    glm::ivec2 lo(width, height), hi(-1);
    for (size_t j = 0; j < ct[c].texel.size(); ++j) {
      const glm::ivec2 t(ct[c].texel[j] % width, ct[c].texel[j] / width);
      lo = glm::min(lo, t);
      hi = glm::max(hi, t);
      if (ct[c].covered[j]) {
        ++ch.covered_texels;
        face_covered[ct[c].face[j]] = 1;
      } else {
        ++ch.gutter_texels;
      }
    }
    ch.origin = lo;
    ch.size = hi - lo + 1;
    A.stats.covered_texels += ch.covered_texels;
    A.stats.gutter_texels += ch.gutter_texels;
  }
  A.stats.charts = nc;
  A.stats.faces = nf;
  for (char c : face_covered) A.stats.faces_with_covered_texel += c;
  A.stats.utilization = static_cast<double>(A.stats.covered_texels) / ntex;
  A.stats.claimed = static_cast<double>(A.stats.covered_texels + A.stats.gutter_texels) / ntex;
  return A;
}

void measure_density(Atlas& atlas, const MeshGraph& g) {
  double dmin = std::numeric_limits<double>::infinity(), dmax = 0.0;
  const glm::dvec2 size(atlas.width, atlas.height);
  for (size_t f = 0; f < g.face_count(); ++f) {
    const auto& c = g.corners[f];
    const glm::dvec3 e1 = g.position[c[1]] - g.position[c[0]];
    const glm::dvec3 e2 = g.position[c[2]] - g.position[c[0]];
    const glm::dvec3 x = glm::normalize(e1), y = glm::cross(g.normal[f], x);
    // E: the surface edges in the face's own orthonormal basis (columns); T: the texel edges.
    const double a = glm::dot(e1, x), b = glm::dot(e2, x), cc = glm::dot(e1, y),
                 d = glm::dot(e2, y);
    const auto& tv = atlas.mesh.triangles[f];
    const glm::dvec2 t0 = glm::dvec2(atlas.atlas_uv[tv[0]]) * size;
    const glm::dvec2 t1 = glm::dvec2(atlas.atlas_uv[tv[1]]) * size - t0;
    const glm::dvec2 t2 = glm::dvec2(atlas.atlas_uv[tv[2]]) * size - t0;
    // J = T E^-1; its singular values are Q + R and |Q - R| (2x2 closed form).
    const double det = a * d - b * cc;
    const double p = (t1.x * d - t2.x * cc) / det, q = (t2.x * a - t1.x * b) / det;
    const double r = (t1.y * d - t2.y * cc) / det, s = (t2.y * a - t1.y * b) / det;
    const double E = (p + s) / 2, F = (p - s) / 2, G = (r + q) / 2, H = (r - q) / 2;
    const double Q = std::hypot(E, H), R = std::hypot(F, G);
    dmax = std::max(dmax, Q + R);
    dmin = std::min(dmin, std::abs(Q - R));
  }
  atlas.stats.density_min = dmin;
  atlas.stats.density_max = dmax;
  atlas.stats.density_ratio = dmax / dmin;
}

}  // namespace trillium::pipeline::parameterize
