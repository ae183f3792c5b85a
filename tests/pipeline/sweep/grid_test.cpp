// Grid files (pipeline/sweep/grid.h): keys applied over defaults, the derived light, the flags
// passed to the tools, and errors that name the source and the JSON pointer.
#include <algorithm>
#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "pipeline/sweep/grid.h"

namespace trillium::sweep {
namespace {

using nlohmann::json;

std::string error_of(const json& j) {
  try {
    parse_grid(j, "grid.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Grid, ParsesSettingsOverDefaults) {
  const Grid g = parse_grid(json::parse(R"({
    "defaults": {"atlas_res": 64, "level": 2},
    "settings": [
      {"name": "p", "level": 1, "dense": 1, "mode": "paper", "paper": true, "grid": "euler"},
      {"coeffs": 16, "encoding": "snorm8", "default": true},
      {"name": "t", "error": 0.1, "mode": "wavelet-table", "table_lookup": "nearest", "subdiv": 1,
       "ssaa": 2}
    ],
    "baselines": {"sh_orders": [3, 5], "ibl": false}
  })"),
                            "g");
  ASSERT_EQ(g.settings.size(), 3u);
  const Setting& p = g.settings[0];
  EXPECT_EQ(p.bake.level, 1);
  EXPECT_EQ(p.bake.atlas_res, 64);
  EXPECT_EQ(p.bake.budget, "dense");
  EXPECT_TRUE(p.paper);
  EXPECT_EQ(p.light.strategy, "table");
  EXPECT_EQ(p.light.level, 1);
  const std::vector<std::string> la = p.light.args();
  EXPECT_NE(std::find(la.begin(), la.end(), "euler"), la.end());
  EXPECT_EQ(g.settings[1].name, "setting-1");
  EXPECT_EQ(g.settings[1].bake.level, 2);
  EXPECT_EQ(g.settings[1].light.strategy, "lookup");
  EXPECT_TRUE(g.settings[1].is_default);
  const std::vector<std::string> ba = g.settings[1].bake.args();
  EXPECT_NE(std::find(ba.begin(), ba.end(), "--coeffs"), ba.end());
  EXPECT_NE(std::find(ba.begin(), ba.end(), "snorm8"), ba.end());
  EXPECT_EQ(g.settings[2].light.level, 2);  // wavelet-table: a table at the bake's level
  const std::vector<std::string> ra = g.settings[2].render.args(), r1 = g.settings[1].render.args();
  const auto ssaa = std::find(ra.begin(), ra.end(), "--ssaa");
  ASSERT_NE(ssaa, ra.end());
  EXPECT_EQ(*(ssaa + 1), "2");
  EXPECT_EQ(std::find(r1.begin(), r1.end(), "--ssaa"), r1.end());  // 1: the player's default
  ASSERT_TRUE(g.settings[2].bake.subdiv.has_value());
  EXPECT_EQ(g.baselines.sh_orders, (std::vector<int>{3, 5}));
  EXPECT_FALSE(g.baselines.ibl);
  EXPECT_TRUE(g.baselines.equal_time);
}

TEST(Grid, ErrorsNameThePointer) {
  EXPECT_EQ(error_of(json::parse(R"({"settings": [{"level": 1}, {"foo": 1}]})")),
            "grid.json: /settings/1/foo: unknown key");
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"level": "two"}]})"))
                .find("/settings/0/level: expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"level": 9}]})"))
                .find("/settings/0/level: 9 outside 0..7"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"ssaa": 9}]})"))
                .find("/settings/0/ssaa: 9 outside 1..8"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"coeffs": 4, "error": 0.1}]})"))
                .find("/settings/0: at most one"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"level": 1, "dense": 2}]})"))
                .find("/settings/0/dense"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"mode": "fast"}]})"))
                .find("/settings/0/mode: 'fast' is not one of"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"name": "a"}, {"name": "a"}]})"))
                .find("/settings/1/name: 'a' used twice"),
            std::string::npos);
  EXPECT_NE(
      error_of(json::parse(R"({"settings": []})")).find("/settings: expected a non-empty array"),
      std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"defaults": {}})")).find("missing \"settings\""),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{}], "extra": 1})")).find("/extra: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{}], "baselines": {"sh_orders": [3, 12]}})"))
                .find("/baselines/sh_orders/1"),
            std::string::npos);
  EXPECT_NE(error_of(json::parse(R"({"settings": [{"lookup_size": 300}]})"))
                .find("/settings/0/lookup_size"),
            std::string::npos);
}

TEST(Grid, FileErrorsNameTheFile) {
  const std::string path = ::testing::TempDir() + "/bad-grid.json";
  { std::ofstream(path) << "{\"settings\": ["; }
  try {
    load_grid(path);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": not JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_grid(::testing::TempDir() + "/no-such-grid.json"), std::invalid_argument);
}

TEST(Grid, BuiltInGridsCoverTheAxes) {
  const Grid d = default_grid(), q = quick_grid();
  EXPECT_GE(d.settings.size(), 12u);
  EXPECT_LE(d.settings.size(), 20u);
  EXPECT_GE(q.settings.size(), 4u);
  std::set<std::string> modes, encodings, budgets, lookups, grids;
  std::set<int> levels, atlases;
  bool subdiv = false, paper = false, def = false;
  for (const Setting& s : d.settings) {
    modes.insert(s.render.mode);
    encodings.insert(s.bake.encoding);
    budgets.insert(s.bake.budget);
    levels.insert(s.bake.level);
    atlases.insert(s.bake.atlas_res);
    if (s.render.mode != "wavelet-lookup") {
      lookups.insert(s.render.table_lookup);
      grids.insert(s.light.grid + s.light.grid_dims);
    }
    subdiv |= s.bake.subdiv.has_value();
    paper |= s.paper && s.bake.budget == "dense" && s.bake.dense == 1 && s.render.mode == "paper";
    def |= s.is_default;
  }
  EXPECT_EQ(modes.size(), 3u);
  EXPECT_GE(encodings.size(), 3u);
  EXPECT_EQ(budgets.size(), 3u);
  EXPECT_GE(levels.size(), 3u);
  EXPECT_GE(atlases.size(), 3u);
  EXPECT_EQ(lookups.size(), 2u);
  EXPECT_GE(grids.size(), 3u);
  EXPECT_TRUE(subdiv);
  EXPECT_TRUE(paper);
  EXPECT_TRUE(def);
  EXPECT_EQ(d.baselines.sh_orders, (std::vector<int>{3, 4, 5, 6, 7, 8}));
}

}  // namespace
}  // namespace trillium::sweep
