// The resident scene: streaming layout plans equal the GPU layout of whole sets, bands arrive
// coarse to fine into the planned ranges, gutters are dilated to their nearest covered texel,
// tables are re-indexed between levels exactly, paper-mode projections equal coarsened leaf
// means, incompatible archives are refused with the archive and the difference named, and the
// memory report adds up.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <glm/packing.hpp>

#include "format/basis/haar_basis.h"
#include "format/basis/projection.h"
#include "format/container/archive_io.h"
#include "format/validate/validator.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/scene/level_maps.h"
#include "runtime/scene/render_frame.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/set_layout_plan.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/validate/corpus.h"
#include "tests/runtime/scene/analytic_scene.h"

namespace trillium::runtime {
namespace {

using testing::analytic_scene;
using testing::AnalyticSceneOptions;

void expect_same_layout(const gpu::SparseSetLayout& a, const gpu::SparseSetLayout& b) {
  EXPECT_EQ(std::memcmp(&a.header, &b.header, sizeof(a.header)), 0);
  ASSERT_EQ(a.words.size(), b.words.size());
  EXPECT_EQ(a.words, b.words);
  ASSERT_EQ(a.bands.size(), b.bands.size());
  for (size_t i = 0; i < a.bands.size(); ++i) {
    EXPECT_EQ(a.bands[i].begin, b.bands[i].begin);
    EXPECT_EQ(a.bands[i].end, b.bands[i].end);
  }
}

TEST(SetLayoutPlan, EqualsTheGpuLayoutOfTheWholeSet) {
  const testing::AnalyticScene& s = analytic_scene();
  std::vector<const format::CoefficientSet*> sets;
  for (const auto& v : s.object.visibility) sets.push_back(&v.coefficients);  // sparse, snorm16
  for (const auto& l : s.object.lobes) sets.push_back(&l.slices);             // float32, snorm16
  sets.push_back(&s.lights[0].table->coefficients);                           // dense, float16
  for (const format::CoefficientSet* set : sets) {
    const gpu::SparseSetLayout whole = gpu::layout_coefficient_set(*set);
    format::CoefficientSet head = *set;
    head.bands.clear();
    gpu::SparseSetLayout plan = plan_sparse_set(head, band_shapes(*set));
    EXPECT_EQ(plan.header.band_count, 0u);
    for (size_t b = 0; b < set->bands.size(); ++b) {
      fill_band(plan, int(b), set->bands[b]);
      plan.header.band_count = uint32_t(b + 1);
    }
    expect_same_layout(plan, whole);
  }
}

TEST(SetLayoutPlan, RefusesABandOfAnotherShape) {
  const format::CoefficientSet& set = analytic_scene().object.visibility[0].coefficients;
  format::CoefficientSet head = set;
  head.bands.clear();
  const gpu::SparseSetLayout plan = plan_sparse_set(head, band_shapes(set));
  EXPECT_THROW(band_words(plan, 0, set.bands[1]), ResidentSceneError);
}

TEST(ResidentScene, StreamsBandsIntoThePlannedLayout) {
  ResidentScene partial = testing::analytic_resident_scene({}, 1);
  const ResidentScene full = testing::analytic_resident_scene({}, -1);
  for (size_t t = 0; t < full.visibility.size(); ++t) {
    EXPECT_EQ(partial.visibility[t].resident_bands(), 1);
    EXPECT_EQ(full.visibility[t].resident_bands(), full.visibility[t].layout.band_total);
    partial.ensure_bands(t, 8);
    expect_same_layout(partial.visibility[t].layout, full.visibility[t].layout);
    // Every item decodes as the archive's set does.
    const format::CoefficientSet& set = analytic_scene().object.visibility[t].coefficients;
    for (uint32_t i = 0; i < set.item_count; i += 7) {
      const basis::SparseWaveletsF a = gpu::decode_item(full.visibility[t].layout, i),
                                   b = set.decode(i);
      EXPECT_EQ(a.nodes, b.nodes);
      EXPECT_EQ(a.details, b.details);
      EXPECT_EQ(a.roots, b.roots);
    }
  }
}

// Draco may reorder vertices and faces and rotate a face's corners, so each face (primitive, and
// per corner the position and atlas uv) is matched to the closest face of the same primitive
// over the three rotations of its corners.
using Face = std::array<std::array<float, 5>, 3>;
std::vector<std::pair<uint32_t, Face>> faces(const ResidentScene& s) {
  std::vector<std::pair<uint32_t, Face>> out;
  for (const glm::uvec4& t : s.triangles) {
    Face f;
    for (int k = 0; k < 3; ++k) {
      const gpu::RenderVertex& v = s.vertices[t[k]];
      f[size_t(k)] = {v.position.x, v.position.y, v.position.z, v.uv.x, v.uv.y};
    }
    out.emplace_back(t.w, f);
  }
  return out;
}

float face_distance(const Face& a, const Face& b) {
  float best = INFINITY;
  for (size_t r = 0; r < 3; ++r) {
    float d = 0.0f;
    for (size_t k = 0; k < 3; ++k) {
      for (size_t j = 0; j < 5; ++j) d = std::max(d, std::abs(a[k][j] - b[(k + r) % 3][j]));
    }
    best = std::min(best, d);
  }
  return best;
}

// The same archives through files (format/container's writer and streaming reader) give the same
// resident scene: packed arrays, BRDF slices whole, every visibility band once streamed.
TEST(ResidentScene, FromFilesEqualsFromMemory) {
  const testing::AnalyticScene& a = analytic_scene();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("resident-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  format::write_object_archive(dir / "object.glb", a.object);
  format::write_light_archive(dir / "light0.glb", a.lights[0]);
  format::write_light_archive(dir / "light1.glb", a.lights[1]);
  SceneOptions so;
  so.normal_maps = a.normal_maps;
  ResidentScene f =
      load_resident_scene((dir / "object.glb").string(),
                          {(dir / "light0.glb").string(), (dir / "light1.glb").string()}, so, 1);
  const ResidentScene m = testing::analytic_resident_scene();
  EXPECT_EQ(f.words, m.words);
  EXPECT_EQ(f.records, m.records);
  ASSERT_EQ(f.triangles.size(), m.triangles.size());
  {
    const auto ff = faces(f), mf = faces(m);
    float worst = 0.0f;
    for (const auto& [prim, a] : ff) {
      float best = INFINITY;
      for (const auto& [prim_b, b] : mf) {
        if (prim == prim_b) best = std::min(best, face_distance(a, b));
      }
      worst = std::max(worst, best);
    }
    // Positions and uvs went through Draco's quantization (well under 1e-3 of the unit scene).
    EXPECT_LT(worst, 1e-3f);
  }
  ASSERT_EQ(f.rho_functions.size(), m.rho_functions.size());
  for (size_t i = 0; i < f.rho_functions.size(); ++i) {
    EXPECT_EQ(f.rho_functions[i].nodes, m.rho_functions[i].nodes) << "rho item " << i;
  }
  for (size_t t = 0; t < f.visibility.size(); ++t) {
    EXPECT_EQ(f.visibility[t].resident_bands(), 1);
    f.ensure_bands(t, 8);
    expect_same_layout(f.visibility[t].layout, m.visibility[t].layout);
  }
  ASSERT_EQ(f.lights.size(), 2u);
  EXPECT_EQ(f.lights[0].prefiltered, m.lights[0].prefiltered);
  EXPECT_EQ(f.wavelet_table(1).floats, m.wavelet_table(1).floats);
  std::filesystem::remove_all(dir);
}

TEST(ResidentScene, GuttersTakeTheirNearestCoveredTexel) {
  const format::VisibilityTexture& tex = analytic_scene().object.visibility[1];
  uint32_t items = 0;
  const std::vector<uint32_t> map = dilated_item_map(tex, &items);
  EXPECT_EQ(items, tex.coefficients.item_count);
  const int w = int(tex.width), h = int(tex.height);
  auto covered = [&](int x, int y) {
    return (tex.coverage[size_t(y * w + x) >> 3] >> ((y * w + x) & 7)) & 1;
  };
  std::vector<int> item_x, item_y;
  uint32_t rank = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!covered(x, y)) continue;
      EXPECT_EQ(map[size_t(y * w + x)], rank++);
      item_x.push_back(x);
      item_y.push_back(y);
    }
  }
  // An uncovered texel's item is at the smallest 4-connected (Manhattan) distance.
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (covered(x, y)) continue;
      int best = 1 << 30;
      for (size_t i = 0; i < item_x.size(); ++i)
        best = std::min(best, std::abs(item_x[i] - x) + std::abs(item_y[i] - y));
      const uint32_t it = map[size_t(y * w + x)];
      ASSERT_LT(it, items);
      EXPECT_EQ(std::abs(item_x[it] - x) + std::abs(item_y[it] - y), best) << x << "," << y;
    }
  }
}

TEST(ResidentScene, WaveletTableIsTheTableReindexed) {
  // Object at level 2, table at level 3: the table's nodes of depth < 2 at their level-2 ids.
  AnalyticSceneOptions o;
  o.level = 2;
  o.table_level = 3;
  o.k = 30;
  const testing::AnalyticScene& a = analytic_scene(o);
  const ResidentScene s = testing::analytic_resident_scene(o);
  const PackedTable& t = s.wavelet_table(0);
  const format::CoefficientSet& set = a.lights[0].table->coefficients;
  const basis::TreeShape from{2}, to{1};
  for (uint32_t item : {0u, 5u, 100u, 3u * 300u + 2u}) {
    const basis::SparseWaveletsF f = set.decode(item);
    const float* e = t.floats.data() + size_t(item / 3) * t.stride;
    for (int r = 0; r < 20; ++r) EXPECT_EQ(e[3 * r + item % 3], f.roots[size_t(r)]);
    int checked = 0;
    for (size_t j = 0; j < f.nodes.size(); ++j) {
      const basis::NodePath p = basis::decode_node(from, f.nodes[j]);
      if (p.depth >= 2) continue;
      const uint32_t w = basis::encode_node(to, p);
      for (int l = 0; l < 3; ++l)
        EXPECT_EQ(e[60 + 9 * w + 3 * l + item % 3], f.details[j][size_t(l)]);
      ++checked;
    }
    EXPECT_EQ(checked, 20 * 5);  // every wavelet of a level-2 basis
  }
}

TEST(ResidentScene, PaperProjectionsAreCoarsenedLeafMeans) {
  const ResidentScene s = testing::analytic_resident_scene();
  const basis::HaarBasis& fine = basis::HaarBasis::at_level(s.level);
  for (int p = 1; p <= 2; ++p) {
    const PaperData& pd = s.paper_data(p);
    const basis::HaarBasis& coarse = basis::HaarBasis::at_level(p);
    ASSERT_EQ(pd.leaves, coarse.size());
    for (uint32_t item : {0u, 17u, 200u}) {
      const basis::SparseWaveletsF f = gpu::decode_item(s.visibility[0].layout, item);
      const std::vector<double> means =
          fine.synthesise_means(basis::densify(fine, basis::convert<double>(f)));
      const std::vector<double> cm = basis::coarsen_leaf_means(means, s.level, p);
      for (uint32_t t = 0; t < pd.leaves; ++t) {
        const uint32_t w = pd.words[pd.words[0] + item * (pd.leaves / 2) + t / 2];
        const float c = (t & 1) ? glm::unpackHalf2x16(w).y : glm::unpackHalf2x16(w).x;
        const double expect = cm[t] * std::sqrt(coarse.tree().leaf_areas()[t]);
        EXPECT_NEAR(c, expect, 2e-3 * std::max(1.0, std::fabs(expect)))
            << "p " << p << " leaf " << t;
      }
    }
  }
  // leaf_scaling_at agrees with the transforms in double.
  const basis::SparseWaveletsF f = s.rho_functions[0];
  const std::vector<float> leaf = leaf_scaling_at(f, s.level, s.level);
  std::vector<double> dense = basis::densify(fine, basis::convert<double>(f));
  std::vector<double> ref(fine.size());
  fine.inverse(dense, ref);
  for (size_t t = 0; t < ref.size(); ++t)
    EXPECT_NEAR(leaf[t], ref[t], 1e-6 * std::max(1.0, std::fabs(ref[t])));
}

// The plan from the counts equals what the built scene holds in the parts it covers, and a
// budget below it is refused with its code before anything is allocated.
TEST(ResidentScene, PlannedMemoryIsCheckedAgainstTheBudget) {
  const testing::AnalyticScene& a = analytic_scene();
  std::vector<std::vector<BandShape>> shapes;
  for (const format::VisibilityTexture& v : a.object.visibility)
    shapes.push_back(band_shapes(v.coefficients));
  SceneOptions so;
  so.normal_maps = a.normal_maps;
  const MemoryReport plan = planned_memory(a.object, a.lights, shapes, so);
  ResidentScene s = make_resident_scene(a.object, a.lights, so);
  s.ensure_all_bands();
  const MemoryReport held = s.cpu_memory();
  MemoryReport copy = held;
  EXPECT_EQ(plan.parts.front().part, "geometry");
  EXPECT_EQ(copy.part("geometry").cpu_bytes, plan.parts.front().cpu_bytes);
  MemoryReport p = plan;
  EXPECT_EQ(p.part("visibility/item-map").cpu_bytes, copy.part("visibility/item-map").cpu_bytes);
  EXPECT_EQ(p.part("weights").cpu_bytes, copy.part("weights").cpu_bytes);
  EXPECT_EQ(p.part("normal-maps").cpu_bytes, copy.part("normal-maps").cpu_bytes);
  uint64_t set_words = 0;
  for (const VisibilityData& v : s.visibility) set_words += v.layout.words.size();
  EXPECT_EQ(p.part("visibility/sets").cpu_bytes, 4 * set_words);
  EXPECT_GT(plan.total_cpu(), plan.total_gpu());

  auto expect_code = [&](SceneOptions o, format::ObjectArchive obj, const std::string& code) {
    try {
      make_resident_scene(std::move(obj), a.lights, o);
      ADD_FAILURE() << "no error; expected " << code;
    } catch (const ResidentSceneError& e) {
      EXPECT_EQ(e.code(), code) << e.what();
      EXPECT_NE(std::string(e.what()).find("[" + code + "]"), std::string::npos) << e.what();
    }
  };
  SceneOptions tight = so;
  tight.budget.host_bytes = plan.total_cpu() - 1;
  expect_code(tight, a.object, "TRL_LIMIT_HOST_BYTES");
  tight.budget.host_bytes = plan.total_cpu();
  EXPECT_NO_THROW(make_resident_scene(a.object, a.lights, tight));
  tight.budget.gpu_bytes = plan.total_gpu() - 1;
  expect_code(tight, a.object, "TRL_LIMIT_GPU_BYTES");
  // An atlas of 16384^2 texels whatever its coverage: refused by the texel budget before its
  // item map (1 GiB) is allocated.
  format::ObjectArchive huge = a.object;
  huge.visibility[0].width = huge.visibility[0].height = 16384;
  expect_code(so, huge, "TRL_LIMIT_ATLAS_TEXELS");
}

// The player's load path reads integers through the reader's checked path: a primitive's
// visibility id of 1e19 is refused with the validator's code and pointer.
TEST(ResidentScene, LoadRefusesAnOutOfRangeIdWithItsCode) {
  const testing::AnalyticScene& a = analytic_scene();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("resident-id-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<uint8_t> bytes = format::object_archive_bytes(a.object);
  nlohmann::json j = testing::glb_json(bytes);
  j["meshes"][0]["primitives"][0]["extensions"][format::kExtensionName]["visibility"] = 1e19;
  const std::vector<uint8_t> hostile = testing::with_json(bytes, j);
  std::ofstream(dir / "object.glb", std::ios::binary)
      .write(reinterpret_cast<const char*>(hostile.data()), std::streamsize(hostile.size()));
  format::write_light_archive(dir / "light.glb", a.lights[0]);
  try {
    load_resident_scene((dir / "object.glb").string(), {(dir / "light.glb").string()});
    ADD_FAILURE() << "the archive was loaded";
  } catch (const format::ArchiveError& e) {
    EXPECT_EQ(e.code(), "TRL_SCHEMA_VALUE_RANGE") << e.what();
    EXPECT_EQ(e.finding().pointer, std::string("/meshes/0/primitives/0/extensions/") +
                                       format::kExtensionName + "/visibility");
  }
}

// One definition of a valid archive, over the whole damaged corpus: what the validator passes
// (no error in the file, its partner or the pair) the runtime builds into a resident scene with
// every band; what it refuses, the reader or the runtime refuses too, with a code or a message.
TEST(ResidentScene, BuildsExactlyTheCorpusArchivesTheValidatorPasses) {
  const std::vector<testing::Variant> corpus = testing::damaged_corpus();
  const std::vector<uint8_t> object = format::object_archive_bytes(testing::synthetic_object());
  const std::vector<uint8_t> light = format::light_archive_bytes(testing::synthetic_light());
  size_t built = 0, refused = 0;
  for (const testing::Variant& v : corpus) {
    validate::Options options;
    SceneOptions so;
    if (v.budget) options.budget = so.budget = *v.budget;
    validate::Report report;
    report.files.push_back(validate::validate_bytes(v.bytes, v.name, options));
    const bool is_light = report.files[0].kind == format::ArchiveKind::kLight;
    const std::vector<uint8_t>& obj_bytes = is_light ? object : v.bytes;
    const std::vector<uint8_t>& light_bytes = is_light          ? v.bytes
                                              : v.light.empty() ? light
                                                                : v.light;
    report.files.push_back(
        validate::validate_bytes(is_light ? object : light_bytes, v.name + " (partner)", options));
    validate::check_compatibility(report);
    const bool valid = report.exit_status() == 0;
    format::ReadOptions ro;
    ro.budget = so.budget;
    try {
      const format::ArchiveReader o = format::ArchiveReader::from_bytes(obj_bytes, v.name, ro);
      const format::ArchiveReader l = format::ArchiveReader::from_bytes(light_bytes, v.name, ro);
      ResidentScene s = make_resident_scene(o.read_object(), {l.read_light()}, so);
      s.ensure_all_bands();
      EXPECT_TRUE(valid) << v.name << ": the runtime built what the validator refuses\n"
                         << validate::report_text(report);
      ++built;
    } catch (const format::ArchiveError& e) {
      EXPECT_FALSE(valid) << v.name << ": the reader refused a valid archive: " << e.what();
      ++refused;
    } catch (const ResidentSceneError& e) {
      EXPECT_FALSE(valid) << v.name << ": the runtime refused a valid archive: " << e.what();
      ++refused;
    }
  }
  EXPECT_GE(built, 8u);
  EXPECT_GE(refused, 100u);
  std::printf("%zu corpus archives built, %zu refused by the reader or the runtime\n", built,
              refused);
}

TEST(ResidentScene, RefusesIncompatibleArchives) {
  const testing::AnalyticScene& a = analytic_scene();
  auto expect_error = [&](format::ObjectArchive obj, std::vector<format::LightArchive> lights,
                          const std::string& needle) {
    try {
      make_resident_scene(std::move(obj), std::move(lights));
      ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
    } catch (const ResidentSceneError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {
    auto lights = a.lights;
    lights[1].basis.area_checksum ^= 1;
    expect_error(a.object, lights, "light archive 1: its basis");
  }
  {
    auto lights = a.lights;
    lights[0].basis.wavelet = "other-haar";
    expect_error(a.object, lights, "differs from the object archive's");
  }
  {
    auto obj = a.object;
    obj.lobes[1].slices.level = 2;
    expect_error(obj, a.lights, "lobe 1 ('phong-test'): slices at level 2");
  }
  {
    auto obj = a.object;
    obj.primitives[0].visibility = 5;
    expect_error(obj, a.lights, "primitive 0 ('sphere'): visibility texture 5 of 2");
  }
  {
    auto obj = a.object;
    obj.visibility[0].coefficients.item_count -= 1;
    expect_error(obj, a.lights, "coefficient items for");
  }
  expect_error(a.object, {}, "no light archive");
  // Modes that the light cannot serve.
  const ResidentScene s = testing::analytic_resident_scene();
  ShadingOptions o;
  o.light = 1;
  o.mode = ShadingMode::kWaveletLookup;
  EXPECT_THROW(check_shading_options(s, o), ResidentSceneError);
  o.mode = ShadingMode::kPaper;
  o.paper_level = 3;
  EXPECT_THROW(check_shading_options(s, o), ResidentSceneError);
  o.paper_level = 2;
  EXPECT_NO_THROW(check_shading_options(s, o));
  o.light = 2;
  EXPECT_THROW(check_shading_options(s, o), ResidentSceneError);
}

TEST(ResidentScene, MemoryReportAddsUp) {
  const ResidentScene s = testing::analytic_resident_scene();
  MemoryReport m = s.cpu_memory();
  uint64_t sum = 0;
  for (const PartMemory& p : m.parts) sum += p.cpu_bytes;
  EXPECT_EQ(sum, m.total_cpu());
  EXPECT_GT(m.part("geometry").cpu_bytes, s.vertices.size() * sizeof(gpu::RenderVertex) - 1);
  EXPECT_GT(m.part("visibility/band0").cpu_bytes, 0u);
  const nlohmann::json j = m.to_json();
  EXPECT_EQ(j.back()["part"], "total");
}

}  // namespace
}  // namespace trillium::runtime
