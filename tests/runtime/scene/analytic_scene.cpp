#include "tests/runtime/scene/analytic_scene.h"

#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include <glm/geometric.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"
#include "format/basis/sparse_wavelets.h"
#include "format/container/coefficient_set.h"
#include "format/container/half_float.h"
#include "format/conventions/local_frame.h"
#include "format/conventions/octahedral_map.h"
#include "format/conventions/rotation_grid.h"
#include "format/conventions/view_grid.h"
#include "runtime/lighting/octahedral_sampler.h"

namespace trillium::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;
const glm::dvec3 kSphereCentre(0.0, 0.5, 0.0);
constexpr double kSphereRadius = 0.5;

std::vector<int> band_edges(int level) {
  if (level == 1) return {0, 1};
  if (level == 2) return {0, 1, 2};
  return {0, 1, level - 1, level};
}

bool hits_sphere(const glm::dvec3& p, const glm::dvec3& w) {
  const glm::dvec3 oc = p - kSphereCentre;
  const double b = glm::dot(oc, w);
  const double c = glm::dot(oc, oc) - kSphereRadius * kSphereRadius;
  const double disc = b * b - c;
  if (disc < 0.0) return false;
  const double sq = std::sqrt(disc);
  return c < 0.0 ? -b + sq > 1e-6 : -b - sq > 1e-6;
}

// Leaf means at `level` of a function of local directions, analysed and cut to k nodes.
basis::SparseWaveletsF project_sparse(int level, size_t k, const auto& f) {
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(level);
  std::vector<double> means = basis::project_leaf_means(hb.tree(), f, 2);
  const std::vector<double> dense = hb.analyse_means(means);
  return basis::convert<float>(basis::keep_largest(hb, dense, k));
}

void set_bit(std::vector<uint8_t>& bits, size_t i) {
  bits[i >> 3] |= uint8_t(1u << (i & 7u));
}

format::VisibilityTexture visibility_texture(int level, size_t k, bool furnace,
                                             format::Encoding encoding, uint32_t w, uint32_t h,
                                             const std::vector<bool>& covered,
                                             const auto& point_of) {
  format::VisibilityTexture tex;
  tex.width = w;
  tex.height = h;
  tex.coverage.assign((size_t(w) * h + 7) / 8, 0);
  std::vector<basis::SparseWaveletsF> items;
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const size_t t = size_t(y) * w + x;
      if (!covered[t]) continue;
      set_bit(tex.coverage, t);
      glm::dvec3 p, n, tangent;
      bool ground;
      point_of(x, y, &p, &n, &tangent, &ground);
      const conventions::LocalFrame frame = conventions::make_local_frame(n, tangent);
      items.push_back(project_sparse(level, k, [&](const glm::dvec3& l) {
        const glm::dvec3 wv = frame.to_world(l);
        if (furnace) return 1.0;
        if (glm::dot(wv, n) <= 0.0) return 0.0;
        if (ground) return hits_sphere(p, wv) ? 0.0 : 1.0;
        return wv.y < 0.0 && p.y > 1e-9 ? 0.0 : 1.0;
      }));
    }
  }
  const std::vector<int> edges = band_edges(level);
  tex.coefficients = format::encode_set(level, items, encoding, edges, false);
  return tex;
}

glm::dvec3 light_of(bool furnace, const glm::dvec3& d) {
  return furnace ? glm::dvec3(1.0) : analytic_sky(d);
}

format::RotationTable rotation_table(const conventions::RotationGrid& grid, int level,
                                     bool furnace) {
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(level);
  std::vector<basis::SparseWaveletsF> items;
  for (uint32_t s = 0; s < grid.size(); ++s) {
    const glm::dmat3 r = grid.rotation(s);
    const auto means = basis::project_leaf_means(
        hb.tree(), [&](const glm::dvec3& l) { return light_of(furnace, r * l); }, 2);
    for (int c = 0; c < 3; ++c) {
      std::vector<double> m(means.size());
      for (size_t i = 0; i < means.size(); ++i) m[i] = means[i][c];
      const std::vector<double> dense = hb.analyse_means(m);
      basis::SparseWaveletsF f;
      for (int q = 0; q < basis::kRootCount; ++q) f.roots[size_t(q)] = float(dense[size_t(q)]);
      for (uint32_t w = 0; w < hb.wavelet_count(); ++w) {
        f.nodes.push_back(w);
        f.details.push_back({float(dense[20 + 3 * size_t(w)]), float(dense[21 + 3 * size_t(w)]),
                             float(dense[22 + 3 * size_t(w)])});
      }
      items.push_back(std::move(f));
    }
  }
  format::RotationTable t;
  t.grid = grid.name();
  t.dims = grid.dims();
  const std::vector<int> edges = band_edges(level);
  t.coefficients = format::encode_set(level, items, format::Encoding::kFloat16, edges, true);
  return t;
}

format::PrefilteredEnvironment prefiltered(int base, bool furnace) {
  std::vector<glm::vec3> texels(size_t(base) * size_t(base));
  constexpr int kSub = 4;
  for (int j = 0; j < base; ++j) {
    for (int i = 0; i < base; ++i) {
      glm::dvec3 sum(0.0);
      for (int b = 0; b < kSub; ++b) {
        for (int a = 0; a < kSub; ++a) {
          const glm::dvec2 uv((i + (a + 0.5) / kSub) / base, (j + (b + 0.5) / kSub) / base);
          sum += light_of(furnace, conventions::octahedral_direction(uv));
        }
      }
      texels[size_t(j) * size_t(base) + size_t(i)] = glm::vec3(sum / double(kSub * kSub));
    }
  }
  const lighting::OctahedralMipChain chain = lighting::OctahedralMipChain::from_base(base, texels);
  format::PrefilteredEnvironment p;
  p.mapping = conventions::kOctahedralMappingName;
  p.base_size = uint32_t(base);
  p.mip_count = uint32_t(chain.levels());
  for (int m = 0; m < chain.levels(); ++m) {
    for (const glm::vec3& v : chain.level(m)) {
      for (int c = 0; c < 3; ++c) p.texels.push_back(format::float_to_half(v[c]));
    }
  }
  return p;
}

AnalyticScene build(const AnalyticSceneOptions& o) {
  AnalyticScene a;
  format::ObjectArchive& obj = a.object;
  obj.basis = format::BasisId::current(o.level);

  // Sphere.
  {
    format::Primitive p;
    p.name = "sphere";
    const int S = o.sphere_segments, R = S / 2;
    for (int j = 0; j <= R; ++j) {
      for (int i = 0; i <= S; ++i) {
        const double phi = 2.0 * kPi * i / S, theta = kPi * j / R;
        const glm::dvec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                           std::sin(theta) * std::sin(phi));
        p.positions.push_back(glm::vec3(kSphereCentre + kSphereRadius * n));
        p.normals.push_back(glm::vec3(n));
        p.atlas_uv.push_back(glm::vec2(float(i) / float(S), float(j) / float(R)));
        p.frame_tangent.push_back(
            glm::vec4(float(-std::sin(phi)), 0.0f, float(std::cos(phi)), 1.0f));
      }
    }
    for (int j = 0; j < R; ++j) {
      for (int i = 0; i < S; ++i) {
        const uint32_t v00 = uint32_t(j * (S + 1) + i), v10 = v00 + 1, v01 = v00 + uint32_t(S + 1),
                       v11 = v01 + 1;
        if (j > 0) p.indices.insert(p.indices.end(), {v00, v10, v01});
        if (j + 1 < R) p.indices.insert(p.indices.end(), {v10, v11, v01});
      }
    }
    p.material = 0;
    p.visibility = 0;
    obj.primitives.push_back(std::move(p));
    const uint32_t w = uint32_t(2 * o.sphere_atlas), h = uint32_t(o.sphere_atlas);
    obj.visibility.push_back(visibility_texture(
        o.level, o.k, o.furnace, o.v_encoding, w, h, std::vector<bool>(size_t(w) * h, true),
        [&](uint32_t x, uint32_t y, glm::dvec3* pt, glm::dvec3* n, glm::dvec3* t, bool* ground) {
          const double phi = 2.0 * kPi * (x + 0.5) / w, theta = kPi * (y + 0.5) / h;
          *n = glm::dvec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                          std::sin(theta) * std::sin(phi));
          *pt = kSphereCentre + kSphereRadius * *n;
          *t = glm::dvec3(-std::sin(phi), 0.0, std::cos(phi));
          *ground = false;
        }));
  }
  // Ground.
  const int G = o.ground_atlas;
  auto ground_u = [&](double x) { return float((1.0 + (G - 2) * (x + 2.0) / 4.0) / G); };
  {
    format::Primitive p;
    p.name = "ground";
    for (int j = 0; j <= 4; ++j) {
      for (int i = 0; i <= 4; ++i) {
        const double x = -2.0 + i, z = -2.0 + j;
        p.positions.push_back(glm::vec3(float(x), 0.0f, float(z)));
        p.normals.push_back(glm::vec3(0.0f, 1.0f, 0.0f));
        p.atlas_uv.push_back(glm::vec2(ground_u(x), ground_u(z)));
        p.frame_tangent.push_back(glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
        p.uv0.push_back(glm::vec2(float((x + 2.0) / 4.0), float((z + 2.0) / 4.0)));
        p.tangents.push_back(glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
      }
    }
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const uint32_t v00 = uint32_t(j * 5 + i), v10 = v00 + 1, v01 = v00 + 5, v11 = v01 + 1;
        p.indices.insert(p.indices.end(), {v00, v01, v10, v10, v01, v11});
      }
    }
    p.material = 1;
    p.visibility = 1;
    obj.primitives.push_back(std::move(p));
    std::vector<bool> covered(size_t(G) * G, false);
    for (int y = 1; y < G - 1; ++y)
      for (int x = 1; x < G - 1; ++x) covered[size_t(y) * G + size_t(x)] = true;
    obj.visibility.push_back(visibility_texture(
        o.level, o.k, o.furnace, o.v_encoding, uint32_t(G), uint32_t(G), covered,
        [&](uint32_t x, uint32_t y, glm::dvec3* pt, glm::dvec3* n, glm::dvec3* t, bool* ground) {
          const double px = ((x + 0.5 - 1.0) / (G - 2)) * 4.0 - 2.0;
          const double pz = ((y + 0.5 - 1.0) / (G - 2)) * 4.0 - 2.0;
          *pt = glm::dvec3(px, 0.0, pz);
          *n = glm::dvec3(0.0, 1.0, 0.0);
          *t = glm::dvec3(1.0, 0.0, 0.0);
          *ground = true;
        }));
  }
  // Lobes.
  {
    format::BrdfLobe lambert;
    lambert.kind = "lambert";
    lambert.views = {"constant", 1};
    const std::vector<basis::SparseWaveletsF> l = {
        project_sparse(o.level, 64, [](const glm::dvec3& w) { return std::max(w.z, 0.0) / kPi; })};
    const std::vector<int> edges = band_edges(o.level);
    lambert.slices = format::encode_set(o.level, l, format::Encoding::kFloat32, edges, false);
    obj.lobes.push_back(std::move(lambert));
    format::BrdfLobe phong;
    phong.kind = o.glossy_kind;
    phong.roughness = 0.3;
    phong.views = {"octahedral-hemisphere", 3};
    std::vector<basis::SparseWaveletsF> slices;
    const double e = 12.0;
    for (uint32_t j = 0; j < 3; ++j) {
      for (uint32_t i = 0; i < 3; ++i) {
        const glm::dvec3 wo = conventions::slice_view(i, j, 3);
        const glm::dvec3 r = 2.0 * wo.z * glm::dvec3(0, 0, 1) - wo;
        slices.push_back(project_sparse(o.level, 64, [&](const glm::dvec3& w) {
          return (e + 2.0) / (2.0 * kPi) * std::pow(std::max(0.0, glm::dot(r, w)), e) *
                 std::max(w.z, 0.0);
        }));
      }
    }
    phong.slices = format::encode_set(o.level, slices, format::Encoding::kSnorm16, edges, false);
    // Its directional albedo every 5 degrees (format 1.2; midpoint rule over the hemisphere, 1e-4
    // here), so the renderers' energy correction runs in every test that shades this lobe.
    const int nt = 96, np = 192;
    for (uint32_t k = 0; k < 19; ++k) {
      const double th = conventions::albedo_sample_angle_deg(k, 19) * kPi / 180.0;
      const glm::dvec3 wo(std::sin(th), 0.0, std::cos(th));
      const glm::dvec3 r = 2.0 * wo.z * glm::dvec3(0, 0, 1) - wo;
      double a = 0;
      for (int it = 0; it < nt; ++it) {
        const double ct = (it + 0.5) / nt, st = std::sqrt(1 - ct * ct);
        for (int ip = 0; ip < np; ++ip) {
          const double ph = 2.0 * kPi * (ip + 0.5) / np;
          const glm::dvec3 w(st * std::cos(ph), st * std::sin(ph), ct);
          a += (e + 2.0) / (2.0 * kPi) * std::pow(std::max(0.0, glm::dot(r, w)), e) * ct;
        }
      }
      phong.albedo.push_back(static_cast<float>(a * (2.0 * kPi) / (double(nt) * np)));
    }
    obj.lobes.push_back(std::move(phong));
  }
  // Materials: the sphere's constant, the ground's per texel.
  {
    format::Material m;
    m.name = "sphere";
    m.lobes = {0, 1};
    m.lobe_weights = {glm::vec3(0.6f, 0.3f, 0.2f), glm::vec3(0.25f)};
    if (o.furnace) m.lobe_weights = {glm::vec3(0.5f), glm::vec3(0.0f)};
    obj.materials.push_back(m);
    format::Material g;
    g.name = "ground";
    g.lobes = {0, 1};
    g.weight_texture = o.furnace ? -1 : 0;
    if (o.furnace) g.lobe_weights = {glm::vec3(0.5f), glm::vec3(0.0f)};
    obj.materials.push_back(g);
    format::WeightTexture wt;
    wt.width = uint32_t(G);
    wt.height = uint32_t(G);
    wt.lobe_count = 2;
    for (int lobe = 0; lobe < 2; ++lobe) {
      for (int y = 0; y < G; ++y) {
        for (int x = 0; x < G; ++x) {
          const bool odd = ((x / 2) + (y / 2)) % 2 == 1;
          const glm::vec3 w =
              lobe == 0 ? (odd ? glm::vec3(0.7f, 0.6f, 0.5f) : glm::vec3(0.3f, 0.35f, 0.4f))
                        : glm::vec3(odd ? 0.05f : 0.3f);
          for (int c = 0; c < 3; ++c) wt.texels.push_back(format::float_to_half(w[c]));
          wt.texels.push_back(format::float_to_half(1.0f));
        }
      }
    }
    obj.weights.push_back(std::move(wt));
  }
  // Lights.
  {
    format::LightArchive l0;
    l0.basis = format::BasisId::current(o.table_level);
    l0.table = rotation_table(conventions::RotationGrid::hopf(1, 8), o.table_level, o.furnace);
    l0.prefiltered = prefiltered(64, o.furnace);
    a.lights.push_back(std::move(l0));
    format::LightArchive l1;
    l1.basis = format::BasisId::current(o.table_level);
    l1.intensity = 0.8;
    l1.rotation_deg = 30.0;
    l1.table = rotation_table(conventions::RotationGrid::euler(6, 4, 6), o.table_level, o.furnace);
    a.lights.push_back(std::move(l1));
  }
  // Normal map on the ground.
  {
    auto img = std::make_shared<image::Image>(32, 32, 3);
    for (int y = 0; y < 32; ++y) {
      for (int x = 0; x < 32; ++x) {
        const double u = (x + 0.5) / 32, v = (y + 0.5) / 32, f = 2.0 * kPi * 3.0;
        const double dhdu = 0.4 * std::cos(f * u) * std::sin(f * v);
        const double dhdv = 0.4 * std::sin(f * u) * std::cos(f * v);
        const glm::dvec3 n = glm::normalize(glm::dvec3(-dhdu, dhdv, 1.0));
        for (int c = 0; c < 3; ++c) img->at(x, y, c) = float(0.5 * (n[c] + 1.0));
      }
    }
    a.normal_maps.push_back({"ground", img, 1.0f});
  }
  return a;
}

}  // namespace

glm::dvec3 analytic_sky(const glm::dvec3& d) {
  const glm::dvec3 m = glm::normalize(d);
  glm::dvec3 l =
      m.y >= 0.0 ? glm::dvec3(0.25, 0.4, 0.8) * (0.4 + 0.6 * m.y) : glm::dvec3(0.15, 0.12, 0.1);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(0.6, 0.7, 0.35));
  if (glm::dot(m, sun) > std::cos(10.0 * kPi / 180.0)) l += glm::dvec3(12.0, 11.0, 9.0);
  return l;
}

const AnalyticScene& analytic_scene(const AnalyticSceneOptions& o) {
  static std::mutex mutex;
  static std::map<std::tuple<int, int, size_t, int, int, int, bool, int, std::string>,
                  std::unique_ptr<AnalyticScene>>
      cache;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(o.level, o.table_level, o.k, o.sphere_segments, o.sphere_atlas,
                                   o.ground_atlas, o.furnace, int(o.v_encoding), o.glossy_kind);
  auto& slot = cache[key];
  if (!slot) slot = std::make_unique<AnalyticScene>(build(o));
  return *slot;
}

runtime::ResidentScene analytic_resident_scene(const AnalyticSceneOptions& o, int resident_bands) {
  const AnalyticScene& a = analytic_scene(o);
  runtime::SceneOptions so;
  so.normal_maps = a.normal_maps;
  return runtime::make_resident_scene(a.object, a.lights, so, resident_bands);
}

}  // namespace trillium::testing
