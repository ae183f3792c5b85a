#include "runtime/scene/resident_scene.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>

#include <fmt/core.h>

#include "format/basis/geodesic_tree.h"
#include "format/basis/haar_basis.h"
#include "format/basis/tree_shape.h"
#include "format/container/half_float.h"
#include "format/container/limits.h"
#include "format/conventions/octahedral_map.h"
#include "runtime/lighting/irradiance_map.h"
#include "runtime/scene/level_maps.h"
#include "runtime/scene/lobe_models.h"
#include "runtime/scene/scene_build.h"
#include "runtime/scene/set_layout_plan.h"
#include "runtime/scene/weight_texture.h"

namespace trillium::runtime {
namespace {

static_assert(TRILLIUM_MAX_RHO_STREAMS == format::limits::kMaxRhoStreams,
              "the validator's cap of lobe slices per material is the renderer's");

using format::CoefficientSet;

std::string basis_text(const format::BasisId& b) {
  return fmt::format(
      "level {}, orientation '{}', numbering '{}', wavelet '{}', area checksum {:016x}", b.level,
      b.orientation, b.numbering, b.wavelet, b.area_checksum);
}

void check_basis(const std::string& what, const format::BasisId& b) {
  if (b.level < 0 || b.level > basis::kMaxLevel) {
    throw ResidentSceneError(
        fmt::format("{}: basis level {} outside 0..{}", what, b.level, basis::kMaxLevel));
  }
  const format::BasisId current = format::BasisId::current(b.level);
  if (!(b == current)) {
    throw ResidentSceneError(fmt::format("{}: its basis ({}) is not this build's ({})", what,
                                         basis_text(b), basis_text(current)));
  }
}

uint32_t float_bits(float f) {
  return std::bit_cast<uint32_t>(f);
}

class MemoryBandSource final : public BandSource {
 public:
  explicit MemoryBandSource(std::vector<std::vector<format::CoefficientBand>> bands)
      : bands_(std::move(bands)) {}
  format::CoefficientBand band(size_t texture, int b) const override {
    if (texture >= bands_.size() || b < 0 || size_t(b) >= bands_[texture].size()) {
      throw ResidentSceneError(
          fmt::format("band {} of visibility texture {} is not in the archive", b, texture));
    }
    return bands_[texture][size_t(b)];
  }
  uint64_t bytes() const {
    uint64_t s = 0;
    for (const auto& t : bands_) {
      for (const auto& b : t) s += b.offsets.size() * 4 + b.nodes.size() * 4 + b.codes.size();
    }
    return s;
  }

 private:
  std::vector<std::vector<format::CoefficientBand>> bands_;
};

// Per-slice decoded functions of every lobe (the rho items), kept for paper mode.
struct RhoFunctions {
  std::vector<basis::SparseWaveletsF> items;
};

// An offset into the packed word (or record) arrays: they are indexed by uint32 in the shaders.
uint32_t word_offset(size_t at, const char* what) {
  if (at > UINT32_MAX) {
    throw ResidentSceneError(
        "TRL_LIMIT_WORD_OFFSET",
        fmt::format("object archive: {} at word {} is beyond the 32-bit offsets of the "
                    "packed arrays ({} words)",
                    what, at, uint64_t{UINT32_MAX} + 1));
  }
  return static_cast<uint32_t>(at);
}

std::string bytes_text(uint64_t b) {
  return b >= (uint64_t{1} << 20) ? fmt::format("{} bytes ({:.1f} MiB)", b, double(b) / (1 << 20))
                                  : fmt::format("{} bytes", b);
}

// Words of the GPU layout of a set of this shape (set_layout_plan.cpp's plan_sparse_set).
uint64_t planned_set_words(const CoefficientSet& head, const std::vector<BandShape>& shapes) {
  const uint64_t eb = format::encoding_bytes(head.encoding), items = head.item_count;
  uint64_t words = (20 * items * eb + 3) / 4;
  if (format::encoding_has_scales(head.encoding)) words += 2 * items;
  for (const BandShape& b : shapes) {
    words +=
        head.dense ? format::band_node_count(b.depth_begin, b.depth_end) : items + 1 + b.entries;
    words += (3 * b.entries * eb + 3) / 4;
  }
  return words;
}

// Throws ResidentSceneError with the budget's code when the plan exceeds it, naming the parts.
void check_plan(const MemoryReport& plan, const format::ResourceBudget& budget,
                uint64_t packed_words, uint64_t atlas_texels) {
  if (atlas_texels > budget.atlas_texels) {
    throw ResidentSceneError(
        "TRL_LIMIT_ATLAS_TEXELS",
        fmt::format("object archive: visibility textures of {} texels, beyond the "
                    "budget of {} (4 bytes of item map per texel whatever the "
                    "coverage); raise it with SceneOptions::budget.atlas_texels or "
                    "--max-atlas-texels",
                    atlas_texels, budget.atlas_texels));
  }
  auto parts = [&](bool gpu) {
    std::string out;
    for (const PartMemory& p : plan.parts) {
      const uint64_t b = gpu ? p.gpu_bytes : p.cpu_bytes;
      if (b > 0) out += fmt::format("{}{} {}", out.empty() ? "" : ", ", p.part, bytes_text(b));
    }
    return out;
  };
  if (plan.total_cpu() > budget.host_bytes) {
    throw ResidentSceneError(
        "TRL_LIMIT_HOST_BYTES",
        fmt::format("object archive: the resident scene plans {} of host memory, "
                    "beyond the budget of {} (by part: {}); raise it with "
                    "SceneOptions::budget.host_bytes or --max-host-bytes",
                    bytes_text(plan.total_cpu()), bytes_text(budget.host_bytes), parts(false)));
  }
  if (plan.total_gpu() > budget.gpu_bytes) {
    throw ResidentSceneError(
        "TRL_LIMIT_GPU_BYTES",
        fmt::format("object archive: the resident scene plans {} of GPU memory, "
                    "beyond the budget of {} (by part: {}); raise it with "
                    "SceneOptions::budget.gpu_bytes or --max-gpu-bytes",
                    bytes_text(plan.total_gpu()), bytes_text(budget.gpu_bytes), parts(true)));
  }
  if (packed_words > UINT32_MAX) {
    throw ResidentSceneError(
        "TRL_LIMIT_WORD_OFFSET",
        fmt::format("object archive: the packed word array would hold {} words, "
                    "beyond its 32-bit offsets",
                    packed_words));
  }
}

// Words of the packed array (item maps, weights, normal maps, rho nodes and floats).
uint64_t planned_packed_words(const format::ObjectArchive& object, const SceneOptions& options,
                              uint64_t* rho_words) {
  uint64_t words = 0;
  for (const format::VisibilityTexture& t : object.visibility)
    words += uint64_t(t.width) * t.height;
  for (const format::WeightTexture& w : object.weights) words += weight_texture_words(w);
  for (const NormalMapSource& nm : options.normal_maps) {
    if (nm.image)
      words += uint64_t(std::max(nm.image->width, 0)) * uint64_t(std::max(nm.image->height, 0));
  }
  *rho_words = 0;
  for (const format::BrdfLobe& lobe : object.lobes) {
    const CoefficientSet& set = lobe.slices;
    uint64_t entries = 0;
    for (const format::CoefficientBand& b : set.bands)
      entries += b.entry_count(set.item_count, set.level);
    // Per slice: its node ids, 20 root floats and 3 floats per node; the albedo words are few.
    *rho_words +=
        20 * uint64_t(set.item_count) + 4 * entries + 2 * set.item_count + lobe.albedo.size();
  }
  return words + *rho_words;
}

// An on-demand float table (wavelet or paper mode) within the host budget.
void check_table_budget(const std::string& light, const char* kind, uint64_t bytes,
                        const format::ResourceBudget& budget) {
  if (bytes > budget.host_bytes) {
    throw ResidentSceneError(
        "TRL_LIMIT_HOST_BYTES",
        fmt::format("{}: the {} table would take {} of host memory, beyond the "
                    "budget of {}; raise it with SceneOptions::budget.host_bytes or "
                    "--max-host-bytes",
                    light, kind, bytes_text(bytes), bytes_text(budget.host_bytes)));
  }
}

// The lobe-model records of every lobe (render_layout.h). A uniform metallic-roughness lobe
// takes its metallic factor from the materials that use it; materials that disagree leave it
// without an analytic form (the plain triple product shades it).
std::vector<glm::uvec4> lobe_model_table(const format::ObjectArchive& object) {
  std::vector<std::optional<double>> metallic(object.lobes.size());
  std::vector<bool> conflicting(object.lobes.size(), false);
  for (const format::Material& mat : object.materials) {
    for (int k : mat.lobes) {
      std::optional<double>& m = metallic[size_t(k)];
      if (m && *m != double(mat.metallic)) conflicting[size_t(k)] = true;
      m = double(mat.metallic);
    }
  }
  std::vector<glm::uvec4> table;
  for (size_t k = 0; k < object.lobes.size(); ++k) {
    const format::BrdfLobe& lobe = object.lobes[k];
    const AnalyticLobe a =
        analytic_lobe(lobe.kind, lobe.roughness, conflicting[k] ? std::nullopt : metallic[k]);
    for (const glm::uvec4& r : lobe_model_records(a)) table.push_back(r);
  }
  return table;
}

}  // namespace

MemoryReport planned_memory(const format::ObjectArchive& object,
                            const std::vector<format::LightArchive>& lights,
                            const std::vector<std::vector<BandShape>>& shapes,
                            const SceneOptions& options) {
  MemoryReport m;
  auto both = [&](const std::string& part, uint64_t bytes) {
    m.add_cpu(part, bytes);
    m.add_gpu(part, bytes);
  };
  uint64_t vertices = 0, triangles = 0;
  for (const format::Primitive& p : object.primitives) {
    vertices += p.positions.size();
    triangles += p.indices.size() / 3;
  }
  both("geometry", vertices * sizeof(gpu::RenderVertex) + triangles * 16);
  for (size_t t = 0; t < object.visibility.size(); ++t) {
    const format::VisibilityTexture& tex = object.visibility[t];
    const uint64_t map = 4 * uint64_t(tex.width) * tex.height;
    both("visibility/item-map", map);
    m.add_cpu("visibility/item-map", map);  // the copy kept beside the packed words
    if (t < shapes.size())
      both("visibility/sets", 4 * planned_set_words(tex.coefficients, shapes[t]));
  }
  for (const format::WeightTexture& w : object.weights)
    both("weights", 4 * weight_texture_words(w));
  for (const NormalMapSource& nm : options.normal_maps) {
    if (nm.image)
      both("normal-maps",
           4 * uint64_t(std::max(nm.image->width, 0)) * uint64_t(std::max(nm.image->height, 0)));
  }
  uint64_t rho_words = 0;
  planned_packed_words(object, options, &rho_words);
  both("brdf/slices", 4 * rho_words);
  m.add_cpu("brdf/slices", 4 * rho_words);  // the decoded functions kept for paper mode
  for (const format::LightArchive& la : lights) {
    if (!la.prefiltered) continue;
    const uint64_t values = la.prefiltered->texel_value_count();
    // The halves as stored, their float chain and its split for the lookup mode (CPU); the
    // halves on the GPU.
    m.add_cpu("lighting/prefiltered", values * (2 + 4 + 4));
    m.add_gpu("lighting/prefiltered", values * 2);
    // The remainder's irradiance map: halves and floats (CPU), halves (GPU).
    const uint64_t e = 3 * uint64_t(lighting::kIrradianceSize) * lighting::kIrradianceSize;
    m.add_cpu("lighting/irradiance", e * (2 + 4));
    m.add_gpu("lighting/irradiance", e * 2);
    // The remainder mirrored below the horizon (glossy floors): halves and floats (CPU), halves
    // (GPU).
    m.add_cpu("lighting/remainder-above", values * (2 + 4));
    m.add_gpu("lighting/remainder-above", values * 2);
  }
  return m;
}

std::vector<uint32_t> dilated_item_map(const format::VisibilityTexture& tex, uint32_t* items) {
  const uint32_t w = tex.width, h = tex.height;
  std::vector<uint32_t> map(size_t(w) * h, TRILLIUM_RENDER_NONE);
  std::deque<uint32_t> queue;
  uint32_t rank = 0;
  for (uint32_t t = 0; t < w * h; ++t) {
    if ((tex.coverage[t >> 3] >> (t & 7u)) & 1u) {
      map[t] = rank++;
      queue.push_back(t);
    }
  }
  *items = rank;
  // Multi-source breadth-first search: an uncovered texel takes the item of the first covered
  // texel whose wave reaches it (sources seeded in row-major order, neighbours in the order
  // left, right, up, down), so the result is deterministic.
  while (!queue.empty()) {
    const uint32_t t = queue.front();
    queue.pop_front();
    const uint32_t x = t % w, y = t / w;
    const uint32_t nb[4] = {x > 0 ? t - 1 : t, x + 1 < w ? t + 1 : t, y > 0 ? t - w : t,
                            y + 1 < h ? t + w : t};
    for (uint32_t n : nb) {
      if (map[n] == TRILLIUM_RENDER_NONE) {
        map[n] = map[t];
        queue.push_back(n);
      }
    }
  }
  return map;
}

ResidentScene make_resident_scene(format::ObjectArchive object,
                                  std::vector<format::LightArchive> lights,
                                  const SceneOptions& options, int resident_bands) {
  // The bands stay with a memory source; the scene copies the resident ones into its layout.
  std::vector<std::vector<format::CoefficientBand>> all;
  std::vector<std::vector<BandShape>> shapes;
  for (format::VisibilityTexture& v : object.visibility) {
    shapes.push_back(band_shapes(v.coefficients));
    all.push_back(std::move(v.coefficients.bands));
    v.coefficients.bands.clear();
  }
  auto source = std::make_shared<MemoryBandSource>(std::move(all));
  std::vector<std::string> names;
  for (size_t i = 0; i < lights.size(); ++i) names.push_back(fmt::format("light archive {}", i));
  return detail::build_resident_scene(std::move(object), std::move(lights), options, resident_bands,
                                      std::move(source), shapes, std::move(names));
}

namespace {

// The packed record tables (render_layout.h) as they are built, appended to the scene's records
// table by table at the end (append_records).
struct RecordTables {
  std::vector<gpu::PrimitiveRecord> primitives;
  std::vector<gpu::MaterialRecord> materials;
  std::vector<gpu::MaterialLobeRecord> material_lobes;
  std::vector<gpu::LobeRecord> lobes;
  std::vector<gpu::AtlasRecord> atlases;
  std::vector<PackedWeightTexture> weight_textures;  // 2 records each
  std::vector<gpu::NormalMapRecord> normal_maps;
  std::vector<gpu::RhoItemRecord> rho_items;
};

// Every light archive's basis is the object's (and this build's).
void check_light_bases(const format::ObjectArchive& object,
                       const std::vector<format::LightArchive>& lights,
                       const std::vector<std::string>& light_names) {
  for (size_t i = 0; i < lights.size(); ++i) {
    const format::BasisId& b = lights[i].basis;
    const std::string what = light_names[i];
    if (b.orientation != object.basis.orientation || b.numbering != object.basis.numbering ||
        b.wavelet != object.basis.wavelet) {
      throw ResidentSceneError(fmt::format("{}: basis ({}) differs from the object archive's ({})",
                                           what, basis_text(b), basis_text(object.basis)));
    }
    check_basis(what, b);
  }
}

// The budget, from the counts, before any array is allocated.
void check_scene_budget(const format::ObjectArchive& object,
                        const std::vector<format::LightArchive>& lights,
                        const std::vector<std::vector<BandShape>>& shapes,
                        const SceneOptions& options) {
  uint64_t rho_words = 0, texels = 0;
  for (const format::VisibilityTexture& t : object.visibility)
    texels += uint64_t(t.width) * t.height;
  check_plan(planned_memory(object, lights, shapes, options), options.budget,
             planned_packed_words(object, options, &rho_words), texels);
}

// A primitive's arrays agree in length and name a material and a visibility texture.
void check_primitive(const format::ObjectArchive& object, const format::Primitive& prim,
                     const std::string& where) {
  const size_t n = prim.positions.size();
  if (prim.normals.size() != n || prim.atlas_uv.size() != n || prim.frame_tangent.size() != n) {
    throw ResidentSceneError(
        fmt::format("{}: {} positions but {} normals, {} atlas uvs, {} frame tangents", where, n,
                    prim.normals.size(), prim.atlas_uv.size(), prim.frame_tangent.size()));
  }
  if (prim.indices.size() % 3 != 0) {
    throw ResidentSceneError(fmt::format("{}: {} indices is not a whole number of triangles", where,
                                         prim.indices.size()));
  }
  if (prim.material < 0 || size_t(prim.material) >= object.materials.size()) {
    throw ResidentSceneError(
        fmt::format("{}: material {} of {}", where, prim.material, object.materials.size()));
  }
  if (prim.visibility < 0 || size_t(prim.visibility) >= object.visibility.size()) {
    throw ResidentSceneError(
        fmt::format("{}: visibility texture {} of {} (every primitive needs one)", where,
                    prim.visibility, object.visibility.size()));
  }
}

// Geometry: every primitive's vertices and triangles (global vertex indices), its record, and
// the scene's bounds.
void pack_geometry(const format::ObjectArchive& object, ResidentScene& s, RecordTables& r) {
  s.bounds_min = glm::vec3(INFINITY);
  s.bounds_max = glm::vec3(-INFINITY);
  for (size_t p = 0; p < object.primitives.size(); ++p) {
    const format::Primitive& prim = object.primitives[p];
    const std::string where = fmt::format("object archive: primitive {} ('{}')", p, prim.name);
    check_primitive(object, prim, where);
    const size_t n = prim.positions.size();
    const bool has_uv0 = prim.uv0.size() == n && n > 0;
    const bool has_tangents = prim.tangents.size() == n && n > 0;
    const uint32_t base = static_cast<uint32_t>(s.vertices.size());
    for (size_t v = 0; v < n; ++v) {
      gpu::RenderVertex rv;
      rv.position = glm::vec4(prim.positions[v], 1.0f);
      rv.normal = glm::vec4(prim.normals[v], 0.0f);
      rv.frame_tangent = glm::vec4(glm::vec3(prim.frame_tangent[v]), 0.0f);
      const glm::vec2 uv0 = has_uv0 ? prim.uv0[v] : glm::vec2(0.0f);
      rv.uv = glm::vec4(prim.atlas_uv[v], uv0);
      rv.tangent = has_tangents ? prim.tangents[v] : glm::vec4(0.0f);
      s.vertices.push_back(rv);
      s.bounds_min = glm::min(s.bounds_min, prim.positions[v]);
      s.bounds_max = glm::max(s.bounds_max, prim.positions[v]);
    }
    for (size_t t = 0; t < prim.indices.size(); t += 3) {
      glm::uvec4 tri(0u, 0u, 0u, static_cast<uint32_t>(p));
      for (int k = 0; k < 3; ++k) {
        const uint32_t i = prim.indices[t + size_t(k)];
        if (i >= n) {
          throw ResidentSceneError(
              fmt::format("{}: triangle {} names vertex {} of {}", where, t / 3, i, n));
        }
        tri[k] = base + i;
      }
      s.triangles.push_back(tri);
    }
    gpu::PrimitiveRecord rec;
    rec.material = static_cast<uint32_t>(prim.material);
    rec.atlas = static_cast<uint32_t>(prim.visibility);
    rec.flags = (has_uv0 ? TRILLIUM_PRIMITIVE_HAS_UV0 : 0u) |
                (has_tangents ? TRILLIUM_PRIMITIVE_HAS_TANGENTS : 0u);
    rec.normal_map = TRILLIUM_RENDER_NONE;  // pack_normal_maps() names it
    r.primitives.push_back(rec);
    s.primitive_visibility.push_back(prim.visibility);
  }
  if (s.triangles.empty()) throw ResidentSceneError("object archive: no triangles");
}

// One visibility texture, checked against the object's level: its dilated item map and the plan
// of its set's GPU layout (the bands arrive later, ensure_bands()).
VisibilityData visibility_data(const format::VisibilityTexture& tex, const std::string& where,
                               const std::vector<BandShape>& bands, int level) {
  if (tex.width == 0 || tex.height == 0 ||
      tex.coverage.size() != (size_t(tex.width) * tex.height + 7) / 8) {
    throw ResidentSceneError(fmt::format("{}: {} x {} texels with {} coverage bytes", where,
                                         tex.width, tex.height, tex.coverage.size()));
  }
  VisibilityData v;
  v.width = tex.width;
  v.height = tex.height;
  v.item_map = dilated_item_map(tex, &v.items);
  const CoefficientSet& set = tex.coefficients;
  if (set.level != level) {
    throw ResidentSceneError(fmt::format(
        "{}: coefficients at level {}, the object's basis is level {}", where, set.level, level));
  }
  if (set.item_count != v.items) {
    throw ResidentSceneError(fmt::format("{}: {} coefficient items for {} covered texels", where,
                                         set.item_count, v.items));
  }
  if (v.items == 0) throw ResidentSceneError(fmt::format("{}: no covered texel", where));
  v.bands = bands;
  v.encoding = set.encoding;
  v.dense = set.dense;
  v.layout = plan_sparse_set(set, v.bands);
  return v;
}

// Visibility textures and their atlas records (the item maps' words: pack_item_maps()).
void pack_visibility(const format::ObjectArchive& object,
                     const std::vector<std::vector<BandShape>>& shapes, ResidentScene& s,
                     RecordTables& r) {
  for (size_t t = 0; t < object.visibility.size(); ++t) {
    const format::VisibilityTexture& tex = object.visibility[t];
    const std::string where = fmt::format("object archive: visibility texture {}", t);
    s.visibility.push_back(visibility_data(tex, where, shapes.at(t), s.level));
    gpu::AtlasRecord rec;
    rec.width = tex.width;
    rec.height = tex.height;
    rec.item_map = 0u;
    rec.items = s.visibility.back().items;
    r.atlases.push_back(rec);
  }
}

// A lobe's view grid resolution (1: constant).
uint32_t view_resolution(const format::BrdfLobe& lobe, const std::string& where) {
  if (lobe.views.kind == "constant") return 1;
  if (lobe.views.kind == "octahedral-hemisphere") {
    if (lobe.views.resolution < 2) {
      throw ResidentSceneError(
          fmt::format("{}: octahedral-hemisphere view grid of resolution {} (>= 2)", where,
                      lobe.views.resolution));
    }
    return lobe.views.resolution;
  }
  throw ResidentSceneError(fmt::format(
      "{}: unknown view grid '{}' (constant, octahedral-hemisphere)", where, lobe.views.kind));
}

// Energy correction: a view-dependent lobe's albedo samples and each slice's energy, its
// integral sum over the 20 roots of c_r sqrt(a_r) (haar_basis.h).
void add_slice_energies(const format::BrdfLobe& lobe, const std::string& where,
                        const std::vector<basis::SparseWaveletsF>& rho, LobeData& d) {
  if (d.view_resolution == 1 || lobe.albedo.empty()) return;
  if (lobe.albedo.size() < 2) {
    throw ResidentSceneError(
        fmt::format("{}: {} albedo sample (at least 2)", where, lobe.albedo.size()));
  }
  d.albedo = lobe.albedo;
  const basis::GeodesicTree& tree = basis::GeodesicTree::at_level(0);
  for (uint32_t i = 0; i < lobe.slices.item_count; ++i) {
    double e = 0;
    for (int r = 0; r < basis::kRootCount; ++r) {
      e += double(rho[d.first_item + i].roots[size_t(r)]) *
           std::sqrt(tree.area(tree.shape().root_id(r)));
    }
    d.slice_energy.push_back(static_cast<float>(e));
  }
}

// BRDF lobes: every slice decoded and merged into one sparse float function (rho item),
// returned by rho item; the lobe records (energy words: pack_rho()).
std::vector<basis::SparseWaveletsF> pack_lobes(const format::ObjectArchive& object,
                                               ResidentScene& s, RecordTables& r) {
  std::vector<basis::SparseWaveletsF> rho;
  for (size_t k = 0; k < object.lobes.size(); ++k) {
    const format::BrdfLobe& lobe = object.lobes[k];
    const std::string where = fmt::format("object archive: lobe {} ('{}')", k, lobe.kind);
    LobeData d;
    d.kind = lobe.kind;
    d.roughness = lobe.roughness;
    d.view_resolution = view_resolution(lobe, where);
    if (lobe.slices.level != s.level) {
      throw ResidentSceneError(fmt::format("{}: slices at level {}, the object's basis is level {}",
                                           where, lobe.slices.level, s.level));
    }
    if (lobe.slices.item_count != d.slice_count()) {
      throw ResidentSceneError(fmt::format("{}: {} slices for a view grid of {}", where,
                                           lobe.slices.item_count, d.slice_count()));
    }
    d.first_item = static_cast<uint32_t>(rho.size());
    for (uint32_t i = 0; i < lobe.slices.item_count; ++i) rho.push_back(lobe.slices.decode(i));
    add_slice_energies(lobe, where, rho, d);
    // A Lambert lobe's constant slice is 1/pi cos: the lookup mode shades it in occlusion form
    // (render_layout.h, TRILLIUM_LOBE_LAMBERT).
    const bool lambert = d.kind == "lambert" && d.view_resolution == 1;
    gpu::LobeRecord rec;
    rec.first_rho_item = d.first_item;
    rec.view_resolution = d.view_resolution;
    rec.energy_base = lambert ? TRILLIUM_LOBE_LAMBERT : 0u;
    rec.albedo_samples = static_cast<uint32_t>(d.albedo.size());
    r.lobes.push_back(rec);
    s.lobes.push_back(std::move(d));
  }
  return rho;
}

// A material's lobes exist, blend at most TRILLIUM_MAX_RHO_STREAMS slices, and have a weight
// each (a weight texture of as many lobes, or constants).
void check_material(const format::ObjectArchive& object, const format::Material& mat,
                    const std::string& where, const std::vector<LobeData>& lobes) {
  int streams = 0;
  for (int k : mat.lobes) {
    if (k < 0 || size_t(k) >= lobes.size()) {
      throw ResidentSceneError(fmt::format("{}: lobe {} of {}", where, k, lobes.size()));
    }
    streams += lobes[size_t(k)].view_resolution == 1 ? 1 : 4;
  }
  if (streams > TRILLIUM_MAX_RHO_STREAMS) {
    throw ResidentSceneError(fmt::format("{}: {} lobe slices blended per pixel, at most {}", where,
                                         streams, TRILLIUM_MAX_RHO_STREAMS));
  }
  if (mat.weight_texture >= 0) {
    if (size_t(mat.weight_texture) >= object.weights.size()) {
      throw ResidentSceneError(fmt::format("{}: weight texture {} of {}", where, mat.weight_texture,
                                           object.weights.size()));
    }
    if (object.weights[size_t(mat.weight_texture)].lobe_count != mat.lobes.size()) {
      throw ResidentSceneError(
          fmt::format("{}: weight texture has {} lobes, the material {}", where,
                      object.weights[size_t(mat.weight_texture)].lobe_count, mat.lobes.size()));
    }
  } else if (mat.lobe_weights.size() != mat.lobes.size()) {
    throw ResidentSceneError(fmt::format("{}: {} lobe weights for {} lobes", where,
                                         mat.lobe_weights.size(), mat.lobes.size()));
  }
}

// Materials: their records and material-lobe records (constant weights, or 0 beside a weight
// texture), and their names.
void pack_materials(const format::ObjectArchive& object, ResidentScene& s, RecordTables& r) {
  for (size_t m = 0; m < object.materials.size(); ++m) {
    const format::Material& mat = object.materials[m];
    const std::string where = fmt::format("object archive: material {} ('{}')", m, mat.name);
    check_material(object, mat, where, s.lobes);
    gpu::MaterialRecord rec;
    rec.first_lobe = static_cast<uint32_t>(r.material_lobes.size());
    rec.lobe_count = static_cast<uint32_t>(mat.lobes.size());
    rec.weight_texture =
        mat.weight_texture >= 0 ? uint32_t(mat.weight_texture) : TRILLIUM_RENDER_NONE;
    r.materials.push_back(rec);
    for (size_t k = 0; k < mat.lobes.size(); ++k) {
      gpu::MaterialLobeRecord ml;
      ml.lobe = static_cast<uint32_t>(mat.lobes[k]);
      ml.weight = mat.weight_texture >= 0 ? glm::vec3(0.0f) : mat.lobe_weights[k];
      r.material_lobes.push_back(ml);
    }
    s.material_names.push_back(mat.name);
  }
}

// Words: each visibility texture's item map.
void pack_item_maps(ResidentScene& s, RecordTables& r) {
  for (size_t t = 0; t < s.visibility.size(); ++t) {
    r.atlases[t].item_map = word_offset(s.words.size(), "packed words");
    s.words.insert(s.words.end(), s.visibility[t].item_map.begin(), s.visibility[t].item_map.end());
  }
}

// Words: each weight texture's texels (and mip chain), 2 words of packed halves per texel and
// lobe (runtime/scene/weight_texture.h).
void pack_weight_textures(const format::ObjectArchive& object, ResidentScene& s, RecordTables& r) {
  for (size_t w = 0; w < object.weights.size(); ++w) {
    try {
      const uint32_t base = word_offset(s.words.size(), "packed words");
      r.weight_textures.push_back(append_weight_texture(object.weights[w], base, s.words));
    } catch (const std::invalid_argument& e) {
      throw ResidentSceneError(fmt::format("object archive: weight texture {}: {}", w, e.what()));
    }
  }
}

// Words: each normal map's texels (RGBA8), named by the primitives of its material.
void pack_normal_maps(const SceneOptions& options, ResidentScene& s, RecordTables& r) {
  for (const NormalMapSource& nm : options.normal_maps) {
    const auto it = std::find(s.material_names.begin(), s.material_names.end(), nm.material);
    if (it == s.material_names.end()) {
      if (options.ignore_unknown_materials) continue;
      throw ResidentSceneError(fmt::format(
          "normal map for material '{}': the object archive has no such material", nm.material));
    }
    if (!nm.image || nm.image->width < 1 || nm.image->height < 1 || nm.image->channels < 3) {
      throw ResidentSceneError(
          fmt::format("normal map for material '{}': expected an RGB image", nm.material));
    }
    const uint32_t index = static_cast<uint32_t>(r.normal_maps.size());
    gpu::NormalMapRecord rec;
    rec.width = uint32_t(nm.image->width);
    rec.height = uint32_t(nm.image->height);
    rec.texels = word_offset(s.words.size(), "packed words");
    rec.scale = nm.scale;
    r.normal_maps.push_back(rec);
    const image::Image& img = *nm.image;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) {
        uint32_t word = 0;
        for (int c = 0; c < 3; ++c) {
          const float v = std::clamp(img.at(x, y, c), 0.0f, 1.0f);
          word |= uint32_t(std::lround(v * 255.0f)) << (8 * c);
        }
        s.words.push_back(word | (255u << 24));
      }
    }
    const uint32_t material = static_cast<uint32_t>(it - s.material_names.begin());
    for (gpu::PrimitiveRecord& pr : r.primitives) {
      if (pr.material == material) pr.normal_map = index;
    }
  }
}

// Words: the rho items' node ids (all items' entries in one list), then each item's roots and
// coefficients (float bits), then the lobes' slice energies and albedo samples.
void pack_rho(const std::vector<basis::SparseWaveletsF>& rho, ResidentScene& s, RecordTables& r) {
  auto& words = s.words;
  s.words_a.rho_nodes = word_offset(words.size(), "packed words");
  uint32_t entry = 0;
  for (const basis::SparseWaveletsF& f : rho) {
    gpu::RhoItemRecord rec;
    rec.roots = 0u;
    rec.first_entry = entry;
    rec.entry_count = static_cast<uint32_t>(f.nodes.size());
    rec.coefficients = 0u;
    r.rho_items.push_back(rec);
    words.insert(words.end(), f.nodes.begin(), f.nodes.end());
    entry = word_offset(uint64_t{entry} + f.nodes.size(), "rho entries");
  }
  for (size_t i = 0; i < rho.size(); ++i) {
    r.rho_items[i].roots = word_offset(words.size(), "packed words");
    for (float c : rho[i].roots) words.push_back(float_bits(c));
    r.rho_items[i].coefficients = word_offset(words.size(), "packed words");
    for (const auto& d : rho[i].details) {
      for (float c : d) words.push_back(float_bits(c));
    }
  }
  for (size_t k = 0; k < s.lobes.size(); ++k) {
    if (s.lobes[k].albedo.empty()) continue;
    r.lobes[k].energy_base = word_offset(words.size(), "packed words");
    for (float e : s.lobes[k].slice_energy) words.push_back(float_bits(e));
    for (float a : s.lobes[k].albedo) words.push_back(float_bits(a));
  }
}

// Records, table by table, at the offsets of RenderFrame.records_a / _b and words_a.lobe_models.
void append_records(const format::ObjectArchive& object, const RecordTables& r, ResidentScene& s) {
  auto append = [&](const auto& table) {
    const uint32_t at = word_offset(s.records.size(), "records");
    for (const auto& rec : table) s.records.push_back(gpu::pack_record(rec));
    return at;
  };
  s.records_a.primitives = append(r.primitives);
  s.records_a.materials = append(r.materials);
  s.records_a.material_lobes = append(r.material_lobes);
  s.records_a.lobes = append(r.lobes);
  s.records_b.atlases = append(r.atlases);
  s.records_b.weight_textures = word_offset(s.records.size(), "records");
  for (const PackedWeightTexture& w : r.weight_textures) {
    s.records.push_back(gpu::pack_record(w.texture));
    s.records.push_back(gpu::pack_record(w.levels));
  }
  s.records_b.normal_maps = append(r.normal_maps);
  s.records_b.rho_items = append(r.rho_items);
  const std::vector<glm::uvec4> models = lobe_model_table(object);
  s.words_a.lobe_models = word_offset(s.records.size(), "records");
  s.records.insert(s.records.end(), models.begin(), models.end());
}

// A light's prefiltered map, checked: its float chain, the lookup mode's split of it and the
// remainder's irradiance map.
void load_prefiltered(const format::PrefilteredEnvironment& pe, const std::string& where,
                      const SceneOptions& options, LightData& d) {
  if (pe.mapping != conventions::kOctahedralMappingName) {
    throw ResidentSceneError(fmt::format("{}: prefiltered mapping '{}' (expected '{}')", where,
                                         pe.mapping, conventions::kOctahedralMappingName));
  }
  if (pe.base_size == 0 || (pe.base_size & (pe.base_size - 1)) != 0 || pe.mip_count == 0 ||
      pe.texels.size() != pe.texel_value_count()) {
    throw ResidentSceneError(
        fmt::format("{}: prefiltered environment of base {} with {} mips and {} values", where,
                    pe.base_size, pe.mip_count, pe.texels.size()));
  }
  if (!(std::isfinite(pe.scale) && pe.scale > 0.0f)) {
    throw ResidentSceneError(
        fmt::format("{}: prefiltered scale {} (finite and > 0)", where, pe.scale));
  }
  d.has_prefiltered = true;
  d.prefiltered_scale = pe.scale;
  d.base_size = static_cast<int>(pe.base_size);
  d.mip_count = static_cast<int>(pe.mip_count);
  d.prefiltered = pe.texels;
  d.chain = lighting::OctahedralMipChain::from_half(d.base_size, d.mip_count, d.prefiltered);
  d.split = lighting::split_environment(d.chain, options.light_split);
  d.split_sources = d.split.packed();
  d.irradiance = lighting::remainder_irradiance(d.split);
  d.irradiance_chain =
      lighting::OctahedralMipChain::from_half(lighting::kIrradianceSize, 1, d.irradiance);
}

// A light's rotation table, checked: its grid's lookup tables and the dense set (decoded to
// floats on demand, wavelet_table() and paper_table()).
void load_rotation_table(const format::RotationTable& rt, const std::string& where, LightData& d) {
  conventions::RotationGrid grid = conventions::RotationGrid::euler(1, 2, 1);
  try {
    grid = conventions::RotationGrid::from_name(rt.grid, rt.dims);
  } catch (const std::invalid_argument& e) {
    throw ResidentSceneError(fmt::format("{}: rotation table: {}", where, e.what()));
  }
  const CoefficientSet& set = rt.coefficients;
  if (!set.dense || set.item_count != 3u * grid.size()) {
    throw ResidentSceneError(
        fmt::format("{}: rotation table needs a dense set of 3 x {} items, has {}{}", where,
                    grid.size(), set.item_count, set.dense ? "" : " (sparse)"));
  }
  d.has_table = true;
  d.table_level = set.level;
  d.rotations = build_rotation_tables(grid);
  d.table_set = set;
}

// One light archive: a prefiltered map, a rotation table or both.
LightData load_light(const format::LightArchive& la, const std::string& where,
                     const SceneOptions& options) {
  LightData d;
  d.name = where;
  d.default_intensity = la.intensity;
  d.default_rotation_deg = la.rotation_deg;
  if (la.prefiltered) load_prefiltered(*la.prefiltered, where, options, d);
  if (la.table) load_rotation_table(*la.table, where, d);
  if (!d.has_prefiltered && !d.has_table) {
    throw ResidentSceneError(
        fmt::format("{}: neither a prefiltered environment nor a rotation table", where));
  }
  return d;
}

}  // namespace

ResidentScene detail::build_resident_scene(format::ObjectArchive object,
                                           std::vector<format::LightArchive> lights,
                                           const SceneOptions& options, int resident_bands,
                                           std::shared_ptr<const BandSource> source,
                                           const std::vector<std::vector<BandShape>>& shapes,
                                           std::vector<std::string> light_names) {
  ResidentScene s;
  s.name = "object archive";
  check_basis("object archive", object.basis);
  s.level = object.basis.level;
  s.band_source = std::move(source);
  check_light_bases(object, lights, light_names);
  if (object.primitives.empty()) throw ResidentSceneError("object archive: no primitives");
  s.budget = options.budget;
  check_scene_budget(object, lights, shapes, options);

  RecordTables records;
  pack_geometry(object, s, records);
  pack_visibility(object, shapes, s, records);
  std::vector<basis::SparseWaveletsF> rho = pack_lobes(object, s, records);
  pack_materials(object, s, records);
  pack_item_maps(s, records);
  pack_weight_textures(object, s, records);
  pack_normal_maps(options, s, records);
  s.words_a.atlas_count = static_cast<uint32_t>(s.visibility.size());
  pack_rho(rho, s, records);
  append_records(object, records, s);
  s.rho_functions = std::move(rho);

  for (size_t i = 0; i < lights.size(); ++i)
    s.lights.push_back(load_light(lights[i], light_names[i], options));
  if (s.lights.empty()) throw ResidentSceneError("no light archive");

  const int resident = resident_bands < 0 ? TRILLIUM_MAX_BANDS : resident_bands;
  for (size_t t = 0; t < s.visibility.size(); ++t) {
    s.ensure_bands(t, std::min<int>(resident, s.visibility[t].layout.band_total));
  }
  return s;
}

void ResidentScene::ensure_bands(size_t texture, int count) {
  VisibilityData& v = visibility.at(texture);
  count = std::min(count, v.layout.band_total);
  for (int b = v.resident_bands(); b < count; ++b) {
    if (!band_source) throw ResidentSceneError("visibility bands requested without a band source");
    fill_band(v.layout, b, band_source->band(texture, b));
    v.layout.header.band_count = static_cast<uint32_t>(b + 1);
  }
}

void ResidentScene::ensure_all_bands() {
  for (size_t t = 0; t < visibility.size(); ++t) ensure_bands(t, TRILLIUM_MAX_BANDS);
}

const PackedTable& ResidentScene::wavelet_table(int light) const {
  if (light < 0 || size_t(light) >= lights.size()) {
    throw ResidentSceneError(fmt::format("light {} of {}", light, lights.size()));
  }
  if (auto it = wavelet_tables_.find(light); it != wavelet_tables_.end()) return it->second;
  const LightData& d = lights[size_t(light)];
  if (!d.has_table) {
    throw ResidentSceneError(fmt::format(
        "{}: wavelet-table mode needs a rotation table (this archive has none)", d.name));
  }
  if (d.table_level < level) {
    throw ResidentSceneError(
        fmt::format("{}: the rotation table is at level {}, wavelet-table mode needs level {} "
                    "(the object's) or finer",
                    d.name, d.table_level, level));
  }
  const uint32_t wavelets = level > 0 ? basis::TreeShape{level - 1}.node_count() : 0u;
  const std::vector<uint32_t> to_shading = wavelet_level_map(d.table_level, level);
  PackedTable p;
  p.level = level;
  p.stride = 60u + 9u * wavelets;
  const uint32_t samples = d.rotations.samples;
  check_table_budget(d.name, "wavelet", uint64_t{samples} * p.stride * 4, budget);
  p.floats.assign(size_t(samples) * p.stride, 0.0f);
  for (uint32_t item = 0; item < 3u * samples; ++item) {
    const uint32_t sample = item / 3u, c = item % 3u;
    const basis::SparseWaveletsF f = d.table_set.decode(item);
    float* e = p.floats.data() + size_t(sample) * p.stride;
    for (int r = 0; r < basis::kRootCount; ++r) e[3 * r + int(c)] = f.roots[size_t(r)];
    for (size_t j = 0; j < f.nodes.size(); ++j) {
      const uint32_t w = to_shading[f.nodes[j]];
      if (w == TRILLIUM_RENDER_NONE) continue;
      for (int l = 0; l < 3; ++l)
        e[60 + 9 * size_t(w) + 3 * size_t(l) + c] = f.details[j][size_t(l)];
    }
  }
  return wavelet_tables_.emplace(light, std::move(p)).first->second;
}

const PackedTable& ResidentScene::paper_table(int light, int p_level) const {
  if (light < 0 || size_t(light) >= lights.size()) {
    throw ResidentSceneError(fmt::format("light {} of {}", light, lights.size()));
  }
  const auto key = std::make_pair(light, p_level);
  if (auto it = paper_tables_.find(key); it != paper_tables_.end()) return it->second;
  const LightData& d = lights[size_t(light)];
  if (!d.has_table) {
    throw ResidentSceneError(
        fmt::format("{}: paper mode needs a rotation table (this archive has none)", d.name));
  }
  if (d.table_level < p_level) {
    throw ResidentSceneError(
        fmt::format("{}: the rotation table is at level {}, paper mode at level {} needs it "
                    "at that level or finer",
                    d.name, d.table_level, p_level));
  }
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(p_level);
  const uint32_t leaves = hb.size();
  PackedTable p;
  p.level = p_level;
  p.stride = 3u * leaves;
  const uint32_t samples = d.rotations.samples;
  check_table_budget(d.name, "paper", uint64_t{samples} * p.stride * 4, budget);
  p.floats.assign(size_t(samples) * p.stride, 0.0f);
  for (uint32_t item = 0; item < 3u * samples; ++item) {
    const std::vector<float> leaf =
        leaf_scaling_at(d.table_set.decode(item), d.table_level, p_level);
    float* e = p.floats.data() + size_t(item / 3u) * p.stride;
    for (uint32_t t = 0; t < leaves; ++t) e[3 * size_t(t) + item % 3u] = leaf[t];
  }
  return paper_tables_.emplace(key, std::move(p)).first->second;
}

const PaperData& ResidentScene::paper_data(int p_level) const {
  if (auto it = paper_data_.find(p_level); it != paper_data_.end()) return it->second;
  if (p_level < 1 || p_level > level) {
    throw ResidentSceneError(
        fmt::format("paper mode at level {} needs an object baked at that level or finer "
                    "(this one is level {})",
                    p_level, level));
  }
  const basis::HaarBasis& hb = basis::HaarBasis::at_level(p_level);
  PaperData pd;
  pd.level = p_level;
  pd.leaves = hb.size();
  const auto& tree = hb.tree();
  for (uint32_t t = 0; t < pd.leaves; ++t) {
    pd.inv_sqrt_area.push_back(static_cast<float>(1.0 / std::sqrt(tree.leaf_areas()[t])));
  }
  // Header: per atlas its V base, then the rho base, then the 1 / sqrt(a_t) base.
  pd.words.assign(visibility.size() + 2, 0u);
  for (size_t tex = 0; tex < visibility.size(); ++tex) {
    const VisibilityData& v = visibility[tex];
    // The bands holding depths < p_level; fetched from the source if not resident.
    int needed = 0;
    while (needed < v.layout.band_total && v.bands[size_t(needed)].depth_begin < p_level) ++needed;
    gpu::SparseSetLayout tmp;
    const gpu::SparseSetLayout* layout = &v.layout;
    if (v.resident_bands() < needed) {
      tmp = v.layout;
      for (int b = tmp.header.band_count; b < needed; ++b)
        fill_band(tmp, b, band_source->band(tex, b));
      tmp.header.band_count = static_cast<uint32_t>(needed);
      layout = &tmp;
    }
    pd.words[tex] = static_cast<uint32_t>(pd.words.size());
    for (uint32_t item = 0; item < v.items; ++item) {
      basis::SparseWaveletsF f = gpu::decode_item(*layout, item);
      const std::vector<float> leaf = leaf_scaling_at(f, level, p_level);
      for (uint32_t t = 0; t < pd.leaves; t += 2) {
        pd.words.push_back(uint32_t(format::float_to_half(leaf[t])) |
                           (uint32_t(format::float_to_half(leaf[t + 1])) << 16));
      }
    }
  }
  pd.words[visibility.size()] = static_cast<uint32_t>(pd.words.size());
  for (const basis::SparseWaveletsF& f : rho_functions) {
    const std::vector<float> leaf = leaf_scaling_at(f, level, p_level);
    for (float x : leaf) pd.words.push_back(float_bits(x));
  }
  pd.words[visibility.size() + 1] = static_cast<uint32_t>(pd.words.size());
  for (float x : pd.inv_sqrt_area) pd.words.push_back(float_bits(x));
  return paper_data_.emplace(p_level, std::move(pd)).first->second;
}

MemoryReport ResidentScene::packed_parts() const {
  MemoryReport m;
  m.add_cpu("geometry", vertices.size() * sizeof(gpu::RenderVertex) + triangles.size() * 16);
  uint64_t item_maps = 0, weights = 0, normals = 0;
  for (const VisibilityData& v : visibility) item_maps += v.item_map.size() * 4;
  for (uint32_t i = records_b.weight_textures; i + 1 < records_b.normal_maps; i += 2)
    weights += uint64_t(gpu::trillium_weight_levels_record(records[i + 1]).words) * 4;
  for (uint32_t i = records_b.normal_maps; i < records_b.rho_items; ++i) {
    const gpu::NormalMapRecord n = gpu::trillium_normal_map_record(records[i]);
    normals += uint64_t(n.width) * n.height * 4;
  }
  m.add_cpu("visibility/item-map", item_maps);
  m.add_cpu("weights", weights);
  m.add_cpu("normal-maps", normals);
  m.add_cpu("brdf/slices",
            (words.size() - words_a.rho_nodes) * 4 + (records.size() - records_b.rho_items) * 16);
  m.add_cpu("records", uint64_t(records_b.rho_items) * 16);
  return m;
}

MemoryReport ResidentScene::cpu_memory() const {
  MemoryReport m = packed_parts();
  for (const VisibilityData& v : visibility) {
    m.add_cpu("visibility/item-map", v.item_map.size() * 4);  // the copy kept beside the words
    m.add_cpu("visibility/roots+scales", (v.layout.scales.end) * 4 + sizeof(v.layout.header));
    for (int b = 0; b < v.resident_bands(); ++b) {
      m.add_cpu(fmt::format("visibility/band{}", b), v.layout.bands[size_t(b)].bytes());
    }
  }
  uint64_t light = 0, table = 0;
  for (const LightData& d : lights) {
    light += d.prefiltered.size() * 2;
    for (int lv = 0; lv < d.chain.levels(); ++lv)
      light += d.chain.level(lv).size() * sizeof(glm::vec3);
    table += d.table_set.roots.size() + d.table_set.root_scales.size() * 4 +
             d.table_set.scales.size() * 4;
    for (const auto& b : d.table_set.bands)
      table += b.offsets.size() * 4 + b.nodes.size() * 4 + b.codes.size();
    table += d.rotations.records.size() * sizeof(glm::vec4);
  }
  uint64_t rho = 0;
  for (const basis::SparseWaveletsF& f : rho_functions)
    rho += sizeof(f.roots) + f.nodes.size() * 16;
  m.add_cpu("brdf/slices (decoded)", rho);
  m.add_cpu("lighting/prefiltered", light);
  m.add_cpu("lighting/table", table);
  for (const auto& [k, p] : wavelet_tables_)
    m.add_cpu("lighting/table (wavelet, float)", p.floats.size() * 4);
  for (const auto& [k, p] : paper_tables_)
    m.add_cpu("lighting/table (paper, float)", p.floats.size() * 4);
  for (const auto& [k, p] : paper_data_) m.add_cpu("paper/V+rho", p.words.size() * 4);
  return m;
}

}  // namespace trillium::runtime
