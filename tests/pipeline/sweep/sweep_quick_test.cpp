// ctest sweep_quick: `trillium sweep <sphere-box> --quick` end to end, on a scene made by
// `trillium generate sphere-box` (no downloads). Checks: exit 0; results.csv has >= 4 settings
// and one row of each baseline kind (sh, ibl, mc); every number finite; linear PSNR > 10 dB for
// every setting and baseline; both Pareto fronts non-empty; the paper's row present; the plots
// (the convergence curve of the two lookup levels included) exist, the SVGs are well formed and the
// PNGs decode; results.json parses with one entry per row; a second run reuses the reference, the
// bake and the light. Then bad input: a missing scene, a grid with a bad key (the pointer is
// named), and a failing tool (a stand-in player that exits 3: the setting and the log are named),
// each with a non-zero exit.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "pipeline/sweep/tables.h"
#include "tests/pipeline/sweep/xml_check.h"
#include "tests/support/files.h"
#include "tests/support/run_command.h"

namespace trillium::sweep {
namespace {

namespace fs = std::filesystem;

using Result = testing::CommandResult;
Result run(const std::string& cmd) {
  return testing::run_command(cmd, true);
}

using testing::slurp;

const std::string kTrillium = TRILLIUM_BINARY_DIR "/bin/trillium";

const fs::path& work() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::path(::testing::TempDir()) / ("trillium-sweep-" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    const Result g = run(kTrillium + " generate sphere-box -q -o " + (d / "scene").string());
    if (g.status != 0) throw std::runtime_error("generate failed: " + g.out);
    return d;
  }();
  return dir;
}

TEST(SweepQuick, EndToEnd) {
  const fs::path out = work() / "out";
  const Result r = run(kTrillium + " sweep " + (work() / "scene" / "scene.json").string() +
                       " --quick -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("[1/"), std::string::npos) << "a progress line per setting";

  const std::vector<std::vector<std::string>> t = parse_csv(slurp(out / "results.csv"));
  ASSERT_GE(t.size(), 2u);
  const std::vector<std::string>& header = t[0];
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return size_t(0);
  };
  const std::set<std::string> text_columns = {"name",          "kind",        "budget",
                                              "encoding",      "mode",        "table_lookup",
                                              "rotation_grid", "frame_clock", "note"};
  size_t settings = 0, front_t = 0, front_s = 0, paper = 0;
  std::set<std::string> kinds;
  for (size_t i = 1; i < t.size(); ++i) {
    const auto& row = t[i];
    ASSERT_EQ(row.size(), header.size()) << "row " << i;
    const std::string kind = row[col("kind")];
    kinds.insert(kind);
    settings += kind == "prt";
    for (size_t c = 0; c < header.size(); ++c) {
      if (text_columns.count(header[c]) || row[c].empty()) continue;
      size_t end = 0;
      const double v = std::stod(row[c], &end);
      EXPECT_EQ(end, row[c].size()) << header[c] << " of " << row[col("name")] << ": " << row[c];
      EXPECT_TRUE(std::isfinite(v)) << header[c] << " of " << row[col("name")] << ": " << row[c];
    }
    EXPECT_GT(std::stod(row[col("psnr_linear_db")]), 10.0) << row[col("name")];
    EXPECT_GT(std::stod(row[col("relmse")]), 0.0) << row[col("name")];
    EXPECT_GT(std::stod(row[col("frame_ms")]), 0.0) << row[col("name")];
    if (kind == "prt") {
      EXPECT_GT(std::stod(row[col("gl_frame_ms")]), 0.0);
      EXPECT_GT(std::stod(row[col("cpu_frame_ms")]), 0.0);
      EXPECT_GT(std::stod(row[col("visibility_bytes")]), 0.0);
      EXPECT_GT(std::stod(row[col("light_bytes")]), 0.0);
    }
    front_t += row[col("pareto_time")] == "1";
    front_s += row[col("pareto_size")] == "1";
    paper += row[col("paper")] == "1";
  }
  EXPECT_GE(settings, 4u);
  EXPECT_TRUE(kinds.count("sh") && kinds.count("ibl") && kinds.count("mc"));
  EXPECT_GE(front_t, 1u);
  EXPECT_GE(front_s, 1u);
  EXPECT_EQ(paper, 1u);

  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["rows"].size(), t.size() - 1);
  // The truth's own noise is the margin under the best setting's error, so no score is
  // limited by it.
  ASSERT_TRUE(j["reference_noise_psnr_db"].is_number()) << j.dump();
  double best = 0.0;
  for (const auto& row : j["rows"]) best = std::max(best, row["psnr_linear_db"].get<double>());
  EXPECT_DOUBLE_EQ(j["best_psnr_linear_db"].get<double>(), best);
  EXPECT_GE(j["reference_noise_psnr_db"].get<double>(), best + 6.0) << j.dump();
  EXPECT_NE(slurp(out / "results.md").find("| setting |"), std::string::npos);
  // The quick grid's lookup-l1-c32 and lookup-l2-c32 differ only in level: a convergence curve.
  EXPECT_NE(slurp(out / "error-vs-level.svg").find("wavelet-lookup, coeffs 32"), std::string::npos);
  for (const char* stem : {"error-vs-frame-time", "error-vs-size", "error-vs-level"}) {
    const fs::path svg = out / (std::string(stem) + ".svg"),
                   png = out / (std::string(stem) + ".png");
    ASSERT_TRUE(fs::exists(svg) && fs::exists(png)) << stem;
    EXPECT_EQ(test::xml_problem(slurp(svg)), "") << svg;
    const image::Image img = image::read_image(png, false);
    EXPECT_GT(img.width, 100);
    EXPECT_GT(img.height, 100);
  }

  // Again, one setting of the quick grid with the same flags, no baselines: the reference and
  // the bake and light come from DIR.
  const fs::path grid = work() / "again.json";
  std::ofstream(grid) << R"({"defaults": {"atlas_res": 64, "views": 2, "grid_dims": "1,12"},
    "settings": [{"name": "paper-again", "level": 1, "dense": 1, "mode": "paper"}],
    "baselines": {"sh_orders": [], "ibl": false, "equal_time": false}})";
  const Result again = run(kTrillium + " sweep " + (work() / "scene" / "scene.json").string() +
                           " --grid " + grid.string() + " --size 96x96 -o " + out.string());
  ASSERT_EQ(again.status, 0) << again.out;
  EXPECT_NE(again.out.find("reused (key matches)"), std::string::npos) << again.out;
  EXPECT_NE(again.out.find("s (cached), "), std::string::npos) << "bake: " << again.out;
  EXPECT_NE(again.out.find("KiB (cached)"), std::string::npos) << "light: " << again.out;
  EXPECT_EQ(parse_csv(slurp(out / "results.csv")).size(), 2u);

  // The same setting scored on the meshes' interior alone: fewer pixels than the covered ones
  // (the ground is most of the image), a mask from `trillium reference --no-ground`, a row.
  const Result meshes =
      run(kTrillium + " sweep " + (work() / "scene" / "scene.json").string() + " --grid " +
          grid.string() + " --size 96x96 --score-on meshes -o " + out.string() + " --json -q");
  ASSERT_EQ(meshes.status, 0) << meshes.out;
  const nlohmann::json report = nlohmann::json::parse(meshes.out.substr(meshes.out.find('{')));
  EXPECT_EQ(report.at("scored_on"), "meshes");
  const size_t kept = report.at("scored_pixels").get<size_t>();
  EXPECT_GT(kept, 100u);
  EXPECT_LT(kept, 96u * 96u / 2u);
  EXPECT_TRUE(fs::exists(out / "cache" / "mesh-coverage.exr"));
  EXPECT_NE(slurp(out / "results.md").find("the meshes' interior"), std::string::npos);
}

TEST(SweepQuick, BadInput) {
  const Result missing = run(kTrillium + " sweep " + (work() / "nope.json").string() + " -o " +
                             (work() / "bad").string());
  EXPECT_NE(missing.status, 0);
  EXPECT_NE(missing.out.find("nope.json"), std::string::npos) << missing.out;

  const fs::path grid = work() / "grid.json";
  std::ofstream(grid) << R"({"settings": [{"level": 1, "dense": 1}, {"levle": 2}]})";
  const Result bad_grid = run(kTrillium + " sweep " + (work() / "scene" / "scene.json").string() +
                              " --grid " + grid.string() + " -o " + (work() / "bad").string());
  EXPECT_NE(bad_grid.status, 0);
  EXPECT_NE(bad_grid.out.find(grid.string() + ": /settings/1/levle: unknown key"),
            std::string::npos)
      << bad_grid.out;
  EXPECT_FALSE(fs::exists(work() / "bad" / "results.csv"));
}

TEST(SweepQuick, AFailingToolNamesTheSetting) {
  // The sweep runs the tools next to itself: a copy of trillium beside a player that fails.
  const fs::path tools = work() / "tools";
  fs::create_directories(tools);
  fs::copy_file(kTrillium, tools / "trillium", fs::copy_options::overwrite_existing);
  {
    std::ofstream p(tools / "trillium-player");
    p << "#!/bin/sh\necho 'stand-in player: boom' >&2\nexit 3\n";
  }
  fs::permissions(tools / "trillium-player", fs::perms::owner_all);
  const fs::path grid = work() / "one.json";
  std::ofstream(grid) << R"({"settings": [{"name": "tiny", "level": 1, "dense": 1, "atlas_res": 16,
                             "views": 2, "mode": "wavelet-lookup"}]})";
  const Result r = run((tools / "trillium").string() + " sweep " +
                       (work() / "scene" / "scene.json").string() + " --grid " + grid.string() +
                       " --size 16x16 --reference-spp 4 -o " + (work() / "failing").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.out.find("setting 'tiny': trillium-player failed (exit 3)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("stand-in player: boom"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(work() / "failing" / "results.csv"));
}

}  // namespace
}  // namespace trillium::sweep
