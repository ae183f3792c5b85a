// Extreme lighting (issue 7): a sun of 1e6 times the sky with a 0.25 degree radius (beyond
// float16, so the light archive's prefiltered map carries a scale, format 1.1), float16 rotation
// tables, denormal and 1 x 1 environments, and a 16k x 8k map.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include <fmt/format.h>
#include <glm/gtc/packing.hpp>
#include <nlohmann/json.hpp>

#include "format/container/archive_io.h"
#include "format/container/half_float.h"
#include "pipeline/lighting/prefilter.h"
#include "tests/extremes/harness.h"
#include "tests/format/container/synthetic_archive.h"

namespace trillium::extremes {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

pipeline::EnvironmentSource sun_sky(double ratio, double radius_deg) {
  pipeline::EnvironmentSource env;
  env.name = "sun-sky";
  env.constant = glm::dvec3(1.0);
  env.sun = pipeline::EnvironmentSource::Disk{glm::dvec3(0.0, 1.0, 0.0), radius_deg * kDeg,
                                              glm::dvec3(ratio)};
  return env;
}

TEST(ExtremeLighting, ScaleIsOneWhenTheMapFitsFloat16AndAPowerOfTwoBeyond) {
  EXPECT_EQ(pipeline::prefiltered_scale(0.0), 1.0);
  EXPECT_EQ(pipeline::prefiltered_scale(65504.0), 1.0);
  EXPECT_EQ(pipeline::prefiltered_scale(65505.0), 2.0);
  EXPECT_EQ(pipeline::prefiltered_scale(1e6), 32.0);  // 1e6 / 32 = 31250 <= 32768
  EXPECT_EQ(pipeline::prefiltered_scale(3e38), std::exp2(113.0));
}

// The known issue: a 1e6 sun made `trillium light` fail ("exceeds the float16 range"). Now the
// base mip's peak (the sun's full radiance, 1e6) is stored divided by a power of two and every
// decoded texel is the double-precision mean to float16's precision: 2^-11 relative, or 2^-24
// times the scale absolute below float16's normal range.
TEST(ExtremeLighting, MillionTimesTheSkySunIsStoredWithAScale) {
  const pipeline::EnvironmentSource env = sun_sky(1e6, 0.25);
  pipeline::PrefilterOptions po;
  po.base_size = 1024;  // texels of 0.2 degrees: the 0.25 degree sun covers whole texels
  const format::PrefilteredEnvironment p = pipeline::build_prefiltered(env, po);
  const auto chain =
      pipeline::octahedral_mip_chain(pipeline::octahedral_base_means(env, 1024), 1024);
  double peak = 0;
  for (const auto& level : chain)
    for (const auto& v : level) peak = std::max(peak, v.x);
  EXPECT_GT(peak, 9e5);  // a base texel wholly inside the disk
  EXPECT_EQ(p.scale, float(pipeline::prefiltered_scale(peak)));
  EXPECT_GT(p.scale, 1.0f);
  size_t k = 0;
  double worst = 0;
  for (const auto& level : chain) {
    for (const auto& v : level) {
      for (int c = 0; c < 3; ++c, ++k) {
        ASSERT_TRUE(format::half_is_finite(p.texels[k]));
        const double got = double(format::half_to_float(p.texels[k])) * p.scale;
        ASSERT_LE(format::half_to_float(p.texels[k]), pipeline::kScaledPeak);
        const double err = std::abs(got - v[c]) / (std::abs(v[c]) + std::exp2(-24.0) * p.scale);
        worst = std::max(worst, err);
      }
    }
  }
  EXPECT_LE(worst, std::exp2(-11.0)) << "worst relative error " << worst;
}

std::vector<uint8_t> file_bytes(const fs::path& file) {
  std::ifstream f(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

// Reads a GLB's JSON chunk.
nlohmann::json glb_json(const fs::path& file) {
  return testing::glb_json(file_bytes(file));
}

// Rewrites a GLB's JSON chunk (format/container/glb.h's padding), keeping the BIN chunk's bytes.
void set_glb_json(const fs::path& file, const nlohmann::json& j) {
  const std::vector<uint8_t> out = testing::with_json(file_bytes(file), j);
  write_text(file, std::string(out.begin(), out.end()));
}

// End to end: an upward Lambert quad under the sun at 60 degrees elevation and a sky of 1. The
// answer (1 + 1e6 sigma cos 30 / pi = 17.3) is dominated by the sun.
TEST(ExtremeLighting, MillionTimesTheSkySunRendersWithinToleranceOfTheReference) {
  TempDir dir("sun1e6");
  write_text(dir / "quad.obj", quad_obj(1.0));
  auto scene_with = [&](double ratio, const std::string& name) {
    SceneSpec s;
    s.meshes = {"quad.obj|white|1"};
    s.environment = fmt::format(
        R"({{"sun": {{"direction": [0, 0.8660254, 0.5], "angular_radius_deg": 0.25,
             "radiance": [{0}, {0}, {0}]}}, "constant": [1, 1, 1]}})",
        ratio);
    write_scene(dir / name, s);
    return dir / name;
  };
  const fs::path scene = scene_with(1e6, "scene.json");
  const Outcome o = bake_light_compare(dir, scene, "--level 5 --atlas-res 8", "--level 5", 64);
  ASSERT_TRUE(all_finite(o.runtime));
  const nlohmann::json pre = glb_json(dir / "light.glb")["extensions"]["TRILLIUM_prt_relighting"];
  // The current minor (1.1 introduced scale).
  EXPECT_EQ(pre["version"], fmt::format("{}.{}", format::kFormatMajor, format::kFormatMinor));
  EXPECT_GE(format::kFormatMinor, 1);
  ASSERT_TRUE(pre["lighting"]["prefiltered"].contains("scale"));
  EXPECT_GT(pre["lighting"]["prefiltered"]["scale"].get<double>(), 1.0);
  const Result v = run(tool("trillium-validate") + " " + (dir / "light.glb").string());
  EXPECT_EQ(v.rc, 0) << v.output;
  std::cout << "sun 1e6: " << describe(o.report) << "\n";
  // The reference over fully covered pixels is the analytic answer (its noise with light
  // sampling at 64 spp is < 1e-3): 1 + L sigma cos 30 / pi, sigma = 2 pi (1 - cos 0.25 deg).
  const double answer =
      1.0 + 1e6 * 2 * 3.14159265358979 * (1 - std::cos(0.25 * kDeg)) * 0.8660254 / 3.14159265358979;
  EXPECT_NEAR(covered_mean(o.reference), answer, 0.005 * answer);
  // Measured: runtime mean ratio 1.009, relmse 3.0e-3. The sun (6e-5 sr, smaller than a
  // level-5 leaf of 6.1e-4 sr) is a compact source of the split light (light_split.h): its
  // power lands in exactly one leaf per point, so it is counted once at every level. Before the
  // split the lookup read the prefiltered chain once per child triangle and got 0.848 (2.6e-2).
  // Tolerance: 2 % on the mean (issue 12), relmse 0.01.
  EXPECT_NEAR(o.report.mean_ratio, 1.0, 0.02) << describe(o.report);
  EXPECT_LT(o.report.relmse, 0.01) << describe(o.report);

  // The scale is exact: the same light at 1/64 of the sun and sky fits float16 unscaled, and
  // its image times 64 is the scaled archive's image to float16 rounding (2^-11) and the float
  // sums' order (same order: the evaluator is deterministic).
  const fs::path small = scene_with(1e6 / 64.0, "small.json");
  {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(small));
    j["environment"]["constant"] = {1 / 64.0, 1 / 64.0, 1 / 64.0};
    write_text(small, j.dump());
  }
  const Result l = run(fmt::format("{} light {} -o {} -q --level 5", tool("trillium"),
                                   small.string(), (dir / "small.glb").string()));
  ASSERT_EQ(l.rc, 0) << l.output;
  EXPECT_FALSE(
      glb_json(dir /
               "small.glb")["extensions"]["TRILLIUM_prt_relighting"]["lighting"]["prefiltered"]
          .contains("scale"));
  const image::Image b = render_runtime(dir / "object.glb", dir / "small.glb", small);
  double worst = 0;
  for (size_t i = 0; i < b.data.size(); i += 4) {
    if (b.data[i + 3] < 1.0f) continue;
    worst = std::max(worst, std::abs(64.0 * b.data[i] / o.runtime.data[i] - 1.0));
  }
  EXPECT_LT(worst, 2e-3);
  std::cout << "scale exactness: worst |64 small / scaled - 1| = " << worst << "\n";
}

TEST(ExtremeLighting, InvalidPrefilteredScaleIsNamedByTheValidator) {
  TempDir dir("bad-scale");
  const fs::path light = dir / "light.glb";
  ASSERT_EQ(run(fmt::format("{} light sun:0,1,0,0.25,1e6,1 -o {} -q --lookup-size 64",
                            tool("trillium"), light.string()))
                .rc,
            0);
  nlohmann::json j = glb_json(light);
  for (const auto& [value, code] : {std::pair{nlohmann::json(1e39), "TRL_DATA_PREFILTERED_SCALE"},
                                    std::pair{nlohmann::json(0.0), "TRL_SCHEMA_VALUE_RANGE"},
                                    std::pair{nlohmann::json("4"), "TRL_SCHEMA_TYPE"}}) {
    j["extensions"]["TRILLIUM_prt_relighting"]["lighting"]["prefiltered"]["scale"] = value;
    set_glb_json(light, j);
    const Result v = run(tool("trillium-validate") + " " + light.string());
    EXPECT_EQ(v.rc, 1) << v.output;
    EXPECT_NE(v.output.find(code), std::string::npos) << value << ": " << v.output;
    EXPECT_NE(v.output.find("/lighting/prefiltered/scale"), std::string::npos) << v.output;
  }
}

// The rotation table's coefficients of a 1e6 sun are ~1e3 (power 60 / sqrt(leaf area)):
// float16 holds them, snorm16 scales per item. A sun beyond float16 in the table is refused.
TEST(ExtremeLighting, Float16RotationTableOfAMillionSun) {
  TempDir dir("table16");
  const Result ok = run(fmt::format(
      "{} light sun:0,1,0,0.25,1e6,1 -o {} -q --strategy both --table-level 3 --grid-dims 1,4 "
      "--encoding float16 --lookup-size 64",
      tool("trillium"), (dir / "ok.glb").string()));
  EXPECT_EQ(ok.rc, 0) << ok.output;
  EXPECT_EQ(run(tool("trillium-validate") + " " + (dir / "ok.glb").string()).rc, 0);
  const Result big = run(fmt::format(
      "{} light sun:0,1,0,0.25,1e12,1 -o {} -q --strategy table --table-level 3 --grid-dims 1,4 "
      "--encoding float16",
      tool("trillium"), (dir / "big.glb").string()));
  std::cout << "float16 table of a 1e12 sun: rc " << big.rc << ": " << big.output << "\n";
  EXPECT_NE(big.rc, 0);
  EXPECT_NE(big.output.find("float16"), std::string::npos) << big.output;
  EXPECT_FALSE(fs::exists(dir / "big.glb"));
}

// A furnace quad lit by a map: the answer is the map's radiance.
image::Image furnace_under_map(const TempDir& dir, const image::Image& map, double* ref_mean,
                               const std::string& light_args = "--level 3") {
  image::write_exr(dir / "map.exr", map);
  write_text(dir / "quad.obj", quad_obj(1.0));
  SceneSpec s;
  s.meshes = {"quad.obj|white|1"};
  s.environment = R"({"file": "map.exr"})";
  write_scene(dir / "scene.json", s);
  const Outcome o =
      bake_light_compare(dir, dir / "scene.json", "--level 3 --atlas-res 8", light_args, 16);
  *ref_mean = covered_mean(o.reference);
  return o.runtime;
}

TEST(ExtremeLighting, OneByOneEnvironmentIsAConstant) {
  TempDir dir("env1x1");
  image::Image map(1, 1, 3);
  map.data = {2.0f, 2.0f, 2.0f};
  double ref = 0;
  const Result r = run(fmt::format("{} generate constant --size 1x1 -o {} -q", tool("trillium"),
                                   (dir / "generated.exr").string()));
  std::cout << "generate constant --size 1x1: rc " << r.rc << " " << r.output << "\n";
  ASSERT_EQ(r.rc, 0) << r.output;
  image::Image generated = image::read_image(dir / "generated.exr");
  EXPECT_EQ(generated.width, 1);
  EXPECT_EQ(generated.height, 1);
  const image::Image img = furnace_under_map(dir, map, &ref);
  ASSERT_TRUE(all_finite(img));
  EXPECT_NEAR(ref, 2.0, 2e-3);
  // Tolerance as for the furnace quads (mesh_input_test.cpp): twice the Lambert slice's 7.3e-4
  // measured there, times the radiance.
  EXPECT_NEAR(covered_mean(img), 2.0, 2 * 2e-3);
}

// Denormal radiance (1e-40, below float's normal range, 0 in float16) beside normal texels:
// finite, the same image as with exact zeros, and the upper hemisphere's answer.
TEST(ExtremeLighting, DenormalEnvironmentValues) {
  image::Image runtime[2];
  double ref = 0;
  for (int k = 0; k < 2; ++k) {
    TempDir dir(k == 0 ? "denormal" : "denormal-zero");
    image::Image map(16, 8, 3);
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 16; ++x)
        for (int c = 0; c < 3; ++c) map.at(x, y, c) = y < 4 ? 1.0f : (k == 0 ? 1e-40f : 0.0f);
    ASSERT_TRUE(k == 1 || std::fpclassify(map.at(0, 7, 0)) == FP_SUBNORMAL);
    runtime[k] = furnace_under_map(dir, map, &ref);
    ASSERT_TRUE(all_finite(runtime[k]));
    // Upper hemisphere 1: the upward quad sees exactly 1 (the lower half is below its horizon);
    // the reference's noise at 16 spp: 2.7e-3 measured.
    EXPECT_NEAR(ref, 1.0, 6e-3);
  }
  EXPECT_EQ(runtime[0].data, runtime[1].data);
  std::cout << "denormal map: runtime " << covered_mean(runtime[0]) << ", reference " << ref
            << "\n";
  // Measured: runtime 0.888. The lookup strategy's filtering again: coarse nodes read
  // point samples of coarse mips, which blur the map's black lower half across the quad's
  // horizon (a 16 x 8 map: its sharp horizon is the worst case). Tolerance 15 %.
  EXPECT_NEAR(covered_mean(runtime[0]), ref, 0.15);
}

// A 16384 x 8192 map written procedurally: `trillium light` handles it (time and memory are in
// the report of issue 7). The prefiltered size is given (256) so the suite stays short: at the
// default (4096) the splatting of 2e9 sub-patches takes minutes, which is a benchmark's job.
TEST(ExtremeLighting, SixteenKEnvironment) {
  TempDir dir("env16k");
  const fs::path map = dir / "big.exr", light = dir / "light.glb";
  ASSERT_EQ(run(fmt::format("{} generate constant --size 16384x8192 --radiance 0.5 -o {} -q",
                            tool("trillium"), map.string()))
                .rc,
            0);
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = run(fmt::format("{} light {} -o {} -q --lookup-size 256 --level 3",
                                   tool("trillium"), map.string(), light.string()));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.rc, 0) << r.output;
  std::cout << "16k x 8k light (lookup size 256): " << s << " s\n";
  EXPECT_EQ(run(tool("trillium-validate") + " " + light.string()).rc, 0);
  format::ArchiveReader reader = format::ArchiveReader::open(light);
  const format::LightArchive a = reader.read_light();
  ASSERT_TRUE(a.prefiltered);
  EXPECT_EQ(a.prefiltered->scale, 1.0f);
  // Power is conserved exactly, so the mean of the base level is the radiance to float16
  // rounding; a texel is within the splatting's boundary error (prefilter.h: ~2 %; measured
  // 0.2 % here, 36 source texels per octahedral texel).
  double sum = 0;
  for (size_t i = 0; i < 256u * 256u * 3u; ++i) {
    const float v = glm::unpackHalf1x16(a.prefiltered->texels[i]);
    ASSERT_NEAR(v, 0.5f, 0.01f);
    sum += v;
  }
  EXPECT_NEAR(sum / (256.0 * 256.0 * 3.0), 0.5, 1e-3);
}

}  // namespace
}  // namespace trillium::extremes
