// runtime::default_shading_mode: the mode the player and the embedding API pick from the archives
// (render_frame.h states the rule), for every combination of object level, table level and
// prefiltered map that the rule distinguishes.
#include <gtest/gtest.h>

#include "runtime/scene/render_frame.h"
#include "runtime/scene/resident_scene.h"

namespace trillium::runtime {
namespace {

ShadingMode mode_for(int object_level, bool table, int table_level, bool prefiltered) {
  ResidentScene scene;
  scene.level = object_level;
  LightData light;
  light.has_table = table;
  light.table_level = table_level;
  light.has_prefiltered = prefiltered;
  scene.lights.push_back(std::move(light));
  return default_shading_mode(scene, 0);
}

TEST(DefaultShadingMode, FollowsTheArchives) {
  // The paper preset: a level-1 or 2 object with any table.
  EXPECT_EQ(mode_for(1, true, 1, true), ShadingMode::kPaper);
  EXPECT_EQ(mode_for(2, true, 1, false), ShadingMode::kPaper);
  // The all-frequency preset with `trillium light`'s default level-1 table: the lookup.
  EXPECT_EQ(mode_for(4, true, 1, true), ShadingMode::kWaveletLookup);
  EXPECT_EQ(mode_for(4, false, 0, true), ShadingMode::kWaveletLookup);
  // A table at (or above) the object's level beside a prefiltered map: the table in occlusion form.
  EXPECT_EQ(mode_for(4, true, 4, true), ShadingMode::kWaveletTable);
  EXPECT_EQ(mode_for(3, true, 4, true), ShadingMode::kWaveletTable);
  // A table alone, at any level: the only mode it can serve.
  EXPECT_EQ(mode_for(4, true, 4, false), ShadingMode::kWaveletTable);
  EXPECT_EQ(mode_for(4, true, 1, false), ShadingMode::kWaveletTable);
}

}  // namespace
}  // namespace trillium::runtime
