#include "pipeline/bake/object_bake.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <glm/gtc/packing.hpp>
#include <glm/mat2x2.hpp>
#include <glm/matrix.hpp>

#include "format/basis/haar_basis.h"
#include "format/conventions/view_grid.h"
#include "pipeline/bake/material_plan.h"
#include "pipeline/common/interrupt.h"
#include "pipeline/common/progress.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/slices/slice_mirrors.h"
#include "pipeline/subdivide/subdivide.h"
#include "pipeline/visibility/visibility_bake.h"

namespace trillium::pipeline {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The zero function: for a dense set every node is present (with zeros).
basis::SparseWaveletsF zero_function(int level, bool dense) {
  basis::SparseWaveletsF f;
  if (dense && level > 0) {
    const uint32_t n = basis::TreeShape{level}.internal_count();
    f.nodes.resize(n);
    std::iota(f.nodes.begin(), f.nodes.end(), 0u);
    f.details.assign(n, {0.0f, 0.0f, 0.0f});
  }
  return f;
}

// Squared distance between two functions of one set (the same node lists).
double squared_difference(const basis::SparseWaveletsF& a, const basis::SparseWaveletsF& b) {
  double e = 0;
  for (int r = 0; r < basis::kRootCount; ++r)
    e += double(a.roots[r] - b.roots[r]) * (a.roots[r] - b.roots[r]);
  for (size_t i = 0; i < a.nodes.size(); ++i) {
    for (int l = 0; l < 3; ++l) {
      const double d = double(a.details[i][l]) - b.details[i][l];
      e += d * d;
    }
  }
  return e;
}

std::vector<uint8_t> coverage_bits(const parameterize::Atlas& atlas) {
  std::vector<uint8_t> bits((size_t(atlas.width) * atlas.height + 7) / 8, 0);
  for (const auto& s : atlas.samples) bits[s.texel / 8] |= uint8_t(1u << (s.texel % 8));
  return bits;
}

// A mesh's name as the archive stores it: the importer names a mesh by its absolute file path
// (and a glTF node after '#'), which error messages want; the archive names the file relative
// to the scene file's folder, so the same scene baked in any checkout gives the same bytes and
// no asset carries the build machine's paths.
std::string archive_mesh_name(const std::string& name, const std::filesystem::path& scene_file) {
  const size_t hash = name.find('#');
  const std::filesystem::path file(name.substr(0, hash));
  if (!file.is_absolute()) return name;
  std::filesystem::path rel = file.lexically_relative(scene_file.parent_path());
  if (rel.empty()) rel = file.filename();
  return rel.generic_string() + (hash == std::string::npos ? "" : name.substr(hash));
}

format::Primitive make_primitive(const parameterize::Atlas& atlas,
                                 const std::filesystem::path& scene_file) {
  format::Primitive p;
  const TriangleMesh& m = atlas.mesh;
  p.name = archive_mesh_name(m.name, scene_file);
  p.positions = m.positions;
  p.normals = m.normals;
  p.atlas_uv = atlas.atlas_uv;
  p.frame_tangent.reserve(atlas.frame_tangent.size());
  for (const glm::vec3& t : atlas.frame_tangent) p.frame_tangent.emplace_back(t, 1.0f);
  p.uv0 = m.uvs;
  p.tangents = m.tangents;
  p.indices.reserve(m.triangles.size() * 3);
  for (const glm::uvec3& t : m.triangles) p.indices.insert(p.indices.end(), {t.x, t.y, t.z});
  return p;
}

format::WeightTexture make_weights(const parameterize::Atlas& atlas,
                                   const ResolvedMaterial& material, const MaterialPlan& plan) {
  format::WeightTexture w;
  w.width = atlas.width;
  w.height = atlas.height;
  w.lobe_count = static_cast<uint32_t>(plan.lobes.size());
  const size_t texels = size_t(w.width) * w.height;
  w.texels.assign(texels * 4 * w.lobe_count, glm::packHalf1x16(0.0f));
  const TriangleMesh& m = atlas.mesh;
  const bool has_uv = !m.uvs.empty();
  for (const auto& s : atlas.samples) {
    glm::dvec2 uv(0.0);
    // d uv / d atlas texel of the sample's face (affine on the face, extended over the texel).
    glm::dmat2 j(0.0);
    if (has_uv) {
      const glm::uvec3 t = m.triangles[s.face];
      uv = glm::dvec2(s.barycentric.x * m.uvs[t.x] + s.barycentric.y * m.uvs[t.y] +
                      s.barycentric.z * m.uvs[t.z]);
      const glm::dvec2 size(atlas.width, atlas.height);
      const glm::dvec2 p0 = glm::dvec2(atlas.atlas_uv[t.x]) * size;
      const glm::dmat2 a(glm::dvec2(atlas.atlas_uv[t.y]) * size - p0,
                         glm::dvec2(atlas.atlas_uv[t.z]) * size - p0);
      const glm::dmat2 u(glm::dvec2(m.uvs[t.y] - m.uvs[t.x]), glm::dvec2(m.uvs[t.z] - m.uvs[t.x]));
      const double det = glm::determinant(a);
      if (std::isfinite(det) && std::abs(det) > 1e-12) j = u * glm::inverse(a);
    }
    // The texel's weights are the mean over its footprint (4 x 4 stratified points): B is linear
    // in the weights, so this is the box-filtered texture, where one point at the centre would
    // alias detail finer than a texel (thin metal grout between tiles) into wrong means.
    std::vector<glm::vec3> wk(w.lobe_count, glm::vec3(0.0f));
    constexpr int kSide = 4;
    const int side = has_uv ? kSide : 1;
    for (int sy = 0; sy < side; ++sy) {
      for (int sx = 0; sx < side; ++sx) {
        const glm::dvec2 d((sx + 0.5) / side - 0.5, (sy + 0.5) / side - 0.5);
        const std::vector<glm::vec3> p = texel_weights(material, plan, uv + j * d, has_uv);
        for (uint32_t k = 0; k < w.lobe_count; ++k) wk[k] += p[k] / float(side * side);
      }
    }
    for (uint32_t k = 0; k < w.lobe_count; ++k) {
      uint16_t* px = &w.texels[(size_t(k) * texels + s.texel) * 4];
      for (int c = 0; c < 3; ++c) px[c] = glm::packHalf1x16(wk[k][c]);
      px[3] = glm::packHalf1x16(1.0f);
    }
  }
  return w;
}

// The weights of a textured material over its own texture coordinates, at its textures'
// resolution: texel (x, y) holds the weights at its centre, where the bilinear sampling of the
// source textures (pipeline/reference/texture.h) reads the source texel itself, so the weights
// keep the textures' detail wherever the atlas is (the ground's textured square covers only the
// objects' surroundings) and whatever its resolution.
format::WeightTexture make_material_weights(const ResolvedMaterial& material,
                                            const MaterialPlan& plan) {
  int width = 1, height = 1;
  for (const auto* t : {material.base_color.get(), material.metallic_roughness.get()}) {
    if (!t) continue;
    width = std::max(width, t->width);
    height = std::max(height, t->height);
  }
  format::WeightTexture w;
  w.width = static_cast<uint32_t>(width);
  w.height = static_cast<uint32_t>(height);
  w.lobe_count = static_cast<uint32_t>(plan.lobes.size());
  w.coordinates = format::WeightCoordinates::kMaterial;
  const size_t texels = size_t(w.width) * w.height;
  w.texels.resize(texels * 4 * w.lobe_count);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const glm::dvec2 uv((x + 0.5) / width, (y + 0.5) / height);
      const std::vector<glm::vec3> p = texel_weights(material, plan, uv, true);
      for (uint32_t k = 0; k < w.lobe_count; ++k) {
        uint16_t* px = &w.texels[(size_t(k) * texels + size_t(y) * width + x) * 4];
        for (int c = 0; c < 3; ++c) px[c] = glm::packHalf1x16(p[k][c]);
        px[3] = glm::packHalf1x16(1.0f);
      }
    }
  }
  return w;
}

}  // namespace

format::ObjectArchive bake_object(const scene::Scene& scene, const BakeSettings& s,
                                  BakeReport* report) {
  install_interrupt_handlers();
  BakeReport local;
  BakeReport& rep = report ? *report : local;
  if (s.shard_count < 1 || s.shard_index < 0 || s.shard_index >= s.shard_count) {
    throw std::invalid_argument(
        fmt::format("shard {}/{} is not in 0/N .. N-1/N", s.shard_index, s.shard_count));
  }
  std::unique_ptr<tbb::global_control> limit;
  if (s.threads > 0) {
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                  s.threads);
  }
  const int level = s.level, stored = s.stored_level();
  const bool dense = s.visibility.kind == Budget::Kind::kDense;
  const std::vector<int> bands = s.bands();

  // Geometry.
  auto t0 = Clock::now();
  LoadedScene loaded = import_scene(scene);
  subdivide::SubdivisionOptions sub;
  sub.levels_override = s.subdivision;
  const subdivide::SubdivisionReport srep = subdivide::subdivide_meshes(loaded.meshes, sub);
  rep.seconds_import = since(t0);
  rep.details["import"] = loaded.report.summary();
  rep.inputs = loaded.inputs;
  rep.details["subdivision"] = srep.summary();
  t0 = Clock::now();
  const std::vector<parameterize::Atlas> atlases =
      parameterize::build_atlases(loaded.meshes, s.atlas);
  rep.seconds_atlas = since(t0);
  check_interrupt();

  // Visibility: every claimed texel of every atlas, one global item order.
  std::vector<size_t> first_item(atlases.size() + 1, 0);
  for (size_t a = 0; a < atlases.size(); ++a)
    first_item[a + 1] = first_item[a] + atlases[a].samples.size();
  const size_t total = first_item.back();
  const size_t begin = total * size_t(s.shard_index) / size_t(s.shard_count);
  const size_t end = total * size_t(s.shard_index + 1) / size_t(s.shard_count);
  std::vector<basis::SparseWaveletsF> functions(total);
  std::vector<double> energy(total, 0.0), dropped(total, 0.0);
  std::vector<uint64_t> rays(total, 0);
  std::vector<uint8_t> unoccluded(total, 0);
  t0 = Clock::now();
  {
    const EmbreeScene embree(loaded.meshes);
    const LeafQuadrature quadrature = make_leaf_quadrature(level, s.rays_per_side);
    Progress progress(fmt::format("visibility: {} texels at level {}", end - begin, level),
                      end - begin);
    tbb::enumerable_thread_specific<std::vector<float>> scratch(
        [&] { return std::vector<float>(quadrature.leaf_count()); });
    tbb::parallel_for(
        tbb::blocked_range<size_t>(begin, end, 16), [&](const tbb::blocked_range<size_t>& r) {
          std::vector<float>& means = scratch.local();
          for (size_t i = r.begin(); i != r.end(); ++i) {
            // oneTBB's chunks can be large, so look for Ctrl-C at every texel (an atomic load).
            check_interrupt();
            const size_t a = size_t(std::upper_bound(first_item.begin(), first_item.end(), i) -
                                    first_item.begin()) -
                             1;
            const parameterize::TexelSample& ts = atlases[a].samples[i - first_item[a]];
            const SurfaceSample sample{ts.position, ts.geometric_normal, ts.frame.n, ts.frame.t};
            VisibilityCounters counters;
            bake_visibility(embree, quadrature, sample, means, &counters, s.visibility_fill);
            BudgetResult b = apply_budget(means, level, s.visibility);
            functions[i] = std::move(b.function);
            energy[i] = b.energy;
            dropped[i] = b.dropped_energy;
            rays[i] = counters.rays;
            unoccluded[i] = counters.blocked == 0;
            progress.advance();
          }
        });
    check_interrupt();
  }
  rep.seconds_visibility = since(t0);
  for (size_t i = 0; i < total; ++i) {
    if (i < begin || i >= end) functions[i] = zero_function(stored, dense);
  }

  format::ObjectArchive archive;
  archive.basis = format::BasisId::current(stored);
  double sum_energy = 0, sum_dropped = 0, sum_quant = 0, kept = 0, kept_open = 0;
  uint64_t sum_rays = 0;
  for (size_t a = 0; a < atlases.size(); ++a) {
    format::VisibilityTexture vt;
    vt.width = atlases[a].width;
    vt.height = atlases[a].height;
    vt.coverage = coverage_bits(atlases[a]);
    const std::span<const basis::SparseWaveletsF> items(functions.data() + first_item[a],
                                                        atlases[a].samples.size());
    vt.coefficients = format::encode_set(stored, items, s.encoding, bands, dense);
    for (size_t k = 0; k < items.size(); ++k) {
      const size_t i = first_item[a] + k;
      if (i < begin || i >= end) continue;
      sum_energy += energy[i];
      sum_dropped += dropped[i];
      sum_quant += squared_difference(vt.coefficients.decode(static_cast<uint32_t>(k)), items[k]);
      kept += double(items[k].nodes.size());
      sum_rays += rays[i];
      if (unoccluded[i]) ++rep.unoccluded_texels, kept_open += double(items[k].nodes.size());
    }
    // What an uncovered texel would cost if stored like the average covered one.
    const uint64_t uncovered = uint64_t(vt.width) * vt.height - items.size();
    uint64_t set_bytes = vt.coefficients.roots.size() + vt.coefficients.root_scales.size() * 4 +
                         vt.coefficients.scales.size() * 4;
    for (const auto& b : vt.coefficients.bands)
      set_bytes += b.offsets.size() * 4 + b.nodes.size() * 4 + b.codes.size();
    rep.uncovered_texels += uncovered;
    if (!items.empty()) rep.bytes_saved_uncovered += uncovered * set_bytes / items.size();
    archive.visibility.push_back(std::move(vt));
  }
  rep.texels = total;
  rep.texels_baked = end - begin;
  rep.rays = sum_rays;
  rep.rays_per_second = rep.seconds_visibility > 0 ? double(sum_rays) / rep.seconds_visibility : 0;
  rep.visibility_truncation_error = sum_energy > 0 ? std::sqrt(sum_dropped / sum_energy) : 0;
  rep.visibility_error = sum_energy > 0 ? std::sqrt((sum_dropped + sum_quant) / sum_energy) : 0;
  rep.mean_kept_nodes = rep.texels_baked ? kept / double(rep.texels_baked) : 0;
  rep.mean_kept_nodes_unoccluded =
      rep.unoccluded_texels ? kept_open / double(rep.unoccluded_texels) : 0;
  rep.mean_kept_nodes_occluded =
      rep.texels_baked > rep.unoccluded_texels
          ? (kept - kept_open) / double(rep.texels_baked - rep.unoccluded_texels)
          : 0;

  // BRDF lobes: one slice of each (lobe, mirror orbit of its view grid) projected, the orbit's
  // other slices its mirror images (slice_mirrors.h).
  t0 = Clock::now();
  const MaterialPlans plans = plan_materials(loaded.materials);
  const Budget brdf_budget =
      dense ? s.visibility : Budget{Budget::Kind::kError, 0, s.brdf_error, 1};
  struct OrbitJob {
    size_t lobe;
    size_t first_slice;  // the lobe's first slice in `slices`
    std::vector<MirroredSlice> orbit;
  };
  std::vector<OrbitJob> jobs;
  std::vector<uint32_t> views(plans.lobes.size());
  size_t slice_count = 0;
  for (size_t k = 0; k < plans.lobes.size(); ++k) {
    views[k] = s.views_for(plans.lobes[k]);
    for (std::vector<MirroredSlice>& orbit : slice_orbits(views[k]))
      jobs.push_back({k, slice_count, std::move(orbit)});
    slice_count += size_t(views[k]) * views[k];
  }
  const LeafMirrors mirrors(level);
  std::vector<basis::SparseWaveletsF> slices(slice_count);
  {
    Progress progress(fmt::format("brdf: {} lobes, {} slices, {} projected", plans.lobes.size(),
                                  slice_count, jobs.size()),
                      slice_count);
    tbb::parallel_for(size_t(0), jobs.size(), [&](size_t j) {
      check_interrupt();
      const OrbitJob& job = jobs[j];
      const LobeModel& lobe = plans.lobes[job.lobe];
      const uint32_t n = views[job.lobe], first = job.orbit.front().slice;
      const glm::dvec3 wo = lobe.view_dependent() ? conventions::slice_view(first % n, first / n, n)
                                                  : glm::dvec3(0, 0, 1);
      const std::vector<double> m = project_slice(lobe, wo, level, s.quadrature_for(n));
      for (const MirroredSlice& member : job.orbit) {
        const std::vector<double> md = mirrors.reflect(m, member);  // the first: m itself
        const std::vector<float> mf(md.begin(), md.end());
        slices[job.first_slice + member.slice] = apply_budget(mf, level, brdf_budget).function;
        progress.advance();
      }
    });
    check_interrupt();
  }
  // Directional albedo of each view-dependent lobe (format 1.2): the runtime scales every slice
  // blend to it, so the grid's interpolation does not change a lobe's energy.
  std::vector<std::vector<float>> albedo(plans.lobes.size());
  {
    std::vector<std::pair<size_t, uint32_t>> samples;
    for (size_t k = 0; k < plans.lobes.size(); ++k) {
      if (!plans.lobes[k].view_dependent()) continue;
      albedo[k].resize(kAlbedoSamples);
      for (uint32_t i = 0; i < kAlbedoSamples; ++i) samples.push_back({k, i});
    }
    Progress progress(fmt::format("brdf: albedo of {} lobes", samples.size() / kAlbedoSamples),
                      samples.size());
    tbb::parallel_for(size_t(0), samples.size(), [&](size_t j) {
      check_interrupt();
      const auto [k, i] = samples[j];
      albedo[k][i] = static_cast<float>(albedo_sample(plans.lobes[k], i));
      progress.advance();
    });
    check_interrupt();
  }
  // For --json: each lobe's view grid (BakeSettings::views_for).
  nlohmann::json lobe_info = nlohmann::json::array();
  for (size_t k = 0; k < plans.lobes.size(); ++k) {
    lobe_info.push_back({{"kind", plans.lobes[k].kind()},
                         {"roughness", plans.lobes[k].roughness()},
                         {"views_per_side", views[k]},
                         {"slices", views[k] * views[k]}});
  }
  rep.details["lobes"] = lobe_info;
  size_t at = 0;
  for (size_t k = 0; k < plans.lobes.size(); ++k) {
    format::BrdfLobe lobe;
    lobe.kind = plans.lobes[k].kind();
    lobe.roughness = plans.lobes[k].roughness();
    if (plans.lobes[k].view_dependent()) {
      lobe.views.kind = "octahedral-hemisphere";
      lobe.views.resolution = views[k];
      lobe.albedo = std::move(albedo[k]);
    }
    lobe.slices = format::encode_set(stored, std::span(slices.data() + at, views[k] * views[k]),
                                     s.encoding, bands, dense);
    at += views[k] * views[k];
    archive.lobes.push_back(std::move(lobe));
  }
  rep.seconds_brdf = since(t0);

  // Primitives and materials: a uniform material is one record. A spatially varying one read
  // through texture coordinates is one record and one weight texture over those coordinates;
  // without texture coordinates it gets a record and a weight texture per primitive using it,
  // over that primitive's atlas.
  std::vector<int> uniform_record(plans.materials.size(), -1);
  std::vector<int> textured_record(plans.materials.size(), -1);
  for (size_t a = 0; a < atlases.size(); ++a) {
    format::Primitive p = make_primitive(atlases[a], scene.file);
    p.visibility = static_cast<int>(a);
    const uint32_t mi = atlases[a].mesh.material;
    const MaterialPlan& plan = plans.materials.at(mi);
    auto record = [&] {
      format::Material m;
      m.name = plan.name;
      m.base_color = plan.base_color;
      m.metallic = plan.metallic;
      m.roughness = plan.roughness;
      m.lobes = plan.lobes;
      if (!plan.spatially_varying) m.lobe_weights = plan.constant_weights;
      return m;
    };
    if (!plan.spatially_varying) {
      // A weight texture would hold 4 half floats per texel and lobe.
      rep.bytes_saved_uniform_materials +=
          uint64_t(atlases[a].width) * atlases[a].height * plan.lobes.size() * 8;
      if (uniform_record[mi] < 0) {
        uniform_record[mi] = static_cast<int>(archive.materials.size());
        archive.materials.push_back(record());
      }
      p.material = uniform_record[mi];
    } else if (!atlases[a].mesh.uvs.empty()) {
      if (textured_record[mi] < 0) {
        format::Material m = record();
        m.weight_texture = static_cast<int>(archive.weights.size());
        archive.weights.push_back(make_material_weights(loaded.materials[mi], plan));
        textured_record[mi] = static_cast<int>(archive.materials.size());
        archive.materials.push_back(std::move(m));
      }
      p.material = textured_record[mi];
    } else {
      format::Material m = record();
      m.weight_texture = static_cast<int>(archive.weights.size());
      archive.weights.push_back(make_weights(atlases[a], loaded.materials[mi], plan));
      p.material = static_cast<int>(archive.materials.size());
      archive.materials.push_back(std::move(m));
    }
    archive.primitives.push_back(std::move(p));
  }

  nlohmann::json atlas_info = nlohmann::json::array();
  for (const auto& a : atlases) {
    atlas_info.push_back({{"mesh", archive_mesh_name(a.mesh.name, scene.file)},
                          {"width", a.width},
                          {"height", a.height},
                          {"charts", a.stats.charts},
                          {"covered_texels", a.stats.covered_texels},
                          {"gutter_texels", a.stats.gutter_texels},
                          {"utilization", a.stats.utilization},
                          {"density_ratio", a.stats.density_ratio}});
  }
  archive.bake_info = {{"generator", "trillium bake"},
                       {"settings", s.to_json()},
                       {"texels", total},
                       {"rays", sum_rays},
                       {"atlases", atlas_info}};
  if (s.shard_count > 1) {
    archive.bake_info["shard"] = {
        {"index", s.shard_index}, {"count", s.shard_count}, {"begin", begin}, {"end", end}};
  }
  rep.details["atlases"] = atlas_info;
  return archive;
}

format::ObjectArchive merge_shards(const std::vector<format::ObjectArchive>& shards,
                                   const std::vector<std::string>& names) {
  if (shards.empty()) throw std::invalid_argument("merge: no shards given");
  const size_t n = shards.size();
  std::vector<int> owner_of_index(n, -1);
  for (size_t k = 0; k < n; ++k) {
    const auto& info = shards[k].bake_info;
    if (!info.contains("shard"))
      throw std::invalid_argument(names[k] + ": not a shard (bake it with --shard I/N)");
    const int index = info["shard"]["index"], count = info["shard"]["count"];
    if (count != int(n)) {
      throw std::invalid_argument(
          fmt::format("{}: shard {} of {}, but {} shards were given", names[k], index, count, n));
    }
    if (owner_of_index[size_t(index)] >= 0) {
      throw std::invalid_argument(fmt::format("{}: shard {} given twice (also {})", names[k], index,
                                              names[size_t(owner_of_index[size_t(index)])]));
    }
    owner_of_index[size_t(index)] = int(k);
    const auto& a = shards[k];
    const auto& b = shards[0];
    if (info["settings"] != b.bake_info["settings"] || a.basis != b.basis ||
        a.primitives.size() != b.primitives.size() || a.lobes != b.lobes ||
        a.materials != b.materials || a.weights != b.weights ||
        a.visibility.size() != b.visibility.size()) {
      throw std::invalid_argument(
          fmt::format("{}: baked from a different scene or settings than {}", names[k], names[0]));
    }
    for (size_t p = 0; p < a.primitives.size(); ++p) {
      if (a.primitives[p].positions != b.primitives[p].positions ||
          a.primitives[p].indices != b.primitives[p].indices) {
        throw std::invalid_argument(
            fmt::format("{}: geometry differs from {}", names[k], names[0]));
      }
    }
  }
  format::ObjectArchive out = shards[0];
  uint64_t rays = 0;
  for (const auto& sh : shards) rays += sh.bake_info.value("rays", uint64_t{0});
  out.bake_info.erase("shard");
  out.bake_info["rays"] = rays;
  size_t first = 0;
  for (size_t t = 0; t < out.visibility.size(); ++t) {
    const format::CoefficientSet& ref = out.visibility[t].coefficients;
    std::vector<basis::SparseWaveletsF> items(ref.item_count);
    for (uint32_t i = 0; i < ref.item_count; ++i) {
      const size_t global = first + i;
      const format::ObjectArchive* src = nullptr;
      for (const auto& sh : shards) {
        const size_t b = sh.bake_info["shard"]["begin"], e = sh.bake_info["shard"]["end"];
        if (global >= b && global < e) src = &sh;
      }
      if (!src) throw std::invalid_argument(fmt::format("merge: no shard holds texel {}", global));
      items[i] = src->visibility[t].coefficients.decode(i);
    }
    std::vector<int> edges;
    for (const auto& b : ref.bands) edges.push_back(b.depth_begin);
    if (!ref.bands.empty()) edges.push_back(ref.bands.back().depth_end);
    out.visibility[t].coefficients =
        format::encode_set(ref.level, items, ref.encoding, edges, ref.dense);
    first += ref.item_count;
  }
  return out;
}

}  // namespace trillium::pipeline
