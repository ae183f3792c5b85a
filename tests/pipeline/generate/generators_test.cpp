// Every generator: its files parse as a scene (format/scene) and import (pipeline/import) with the
// documented counts; options that do not apply are errors; output bytes are deterministic.
#include <algorithm>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "format/image/image.h"
#include "format/scene/scene.h"
#include "pipeline/generate/generators.h"
#include "pipeline/import/scene_import.h"
#include "tests/pipeline/generate/test_util.h"

namespace trillium::generate {
namespace {

namespace fs = std::filesystem;

// Small outputs, so the whole suite stays fast.
GenerateOptions small(const std::string& name) {
  GenerateOptions o;
  const GeneratorInfo* g = find_generator(name);
  auto takes = [&](const char* opt) {
    return std::find(g->options.begin(), g->options.end(), opt) != g->options.end();
  };
  o.size = glm::ivec2(16, 16);
  if (g->output == OutputKind::kExrFile) o.size = glm::ivec2(32, 16);
  if (takes("env-size")) o.env_size = glm::ivec2(64, 32);
  if (takes("texture-size")) o.texture_size = 16;
  return o;
}

struct Imported {
  scene::Scene desc;
  pipeline::LoadedScene loaded;
};

Imported load(const fs::path& scene_json) {
  Imported r;
  r.desc = scene::load_scene(scene_json);
  r.loaded = pipeline::import_scene(r.desc);
  return r;
}

double min_y(const pipeline::TriangleMesh& m) {
  double y = std::numeric_limits<double>::infinity();
  for (const glm::vec3& p : m.positions) y = std::min(y, double(p.y));
  return y;
}

TEST(Generators, ListAndLookup) {
  std::set<std::string> names;
  for (const GeneratorInfo& g : generators()) names.insert(g.name);
  for (const char* n : {"sphere-box", "direction-map", "furnace", "textured-floor", "floor-tiles",
                        "constant", "sun-sky", "direction"})
    EXPECT_TRUE(names.count(n)) << n;
  EXPECT_EQ(find_generator("nonesuch"), nullptr);
  testing::TempDir dir;
  try {
    generate("nonesuch", dir.path(), {});
    FAIL() << "no error for an unknown generator";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("known: sphere-box"), std::string::npos) << e.what();
  }
}

TEST(Generators, SphereBox) {
  testing::TempDir dir;
  const auto files = generate("sphere-box", dir.path(), small("sphere-box"));
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].vertices, 10242u);
  EXPECT_EQ(files[0].triangles, 20480u);
  EXPECT_EQ(files[1].vertices, 24u);
  EXPECT_EQ(files[1].triangles, 12u);
  const Imported s = load(dir / "scene.json");
  EXPECT_EQ(s.desc.width, 16);
  ASSERT_TRUE(s.desc.environment.sun.has_value());
  EXPECT_NEAR(s.desc.environment.sun->angular_radius_deg, 0.5, 0);
  EXPECT_TRUE(s.desc.environment.constant.has_value());
  EXPECT_FALSE(s.desc.environment.file.has_value());
  // Sun radiance = ratio x sky: 5e4 x 0.25.
  EXPECT_NEAR(s.desc.environment.sun->radiance.x, 12500.0, 1e-9);
  ASSERT_EQ(s.loaded.meshes.size(), 3u);  // sphere, box, ground
  EXPECT_EQ(s.loaded.meshes[0].triangles.size(), 20480u);
  EXPECT_EQ(s.loaded.meshes[0].vertex_count(), 10242u);
  EXPECT_EQ(s.loaded.meshes[1].triangles.size(), 12u);
  EXPECT_EQ(s.loaded.meshes[1].vertex_count(), 24u);
  EXPECT_TRUE(s.loaded.meshes[2].is_ground);
  // Both stand on the ground (the box is turned about +Y only).
  EXPECT_NEAR(min_y(s.loaded.meshes[0]), 0.0, 1e-6);
  EXPECT_NEAR(min_y(s.loaded.meshes[1]), 0.0, 1e-6);
  for (const auto& e : s.loaded.report.entries) {
    EXPECT_EQ(e.vertices_in, e.vertices_out) << e.mesh << ": the importer had to weld";
    EXPECT_EQ(e.faces_in, e.faces_out) << e.mesh << ": the importer dropped faces";
    EXPECT_FALSE(e.normals_generated) << e.mesh;
  }
}

TEST(Generators, SunOptionsReachTheScene) {
  testing::TempDir dir;
  GenerateOptions o = small("sphere-box");
  o.sun_elevation_deg = 90.0;
  o.radius_deg = 0.25;
  o.ratio = 1e6;
  o.sky = glm::dvec3(2.0);
  generate("sphere-box", dir.path(), o);
  const scene::Scene s = scene::load_scene(dir / "scene.json");
  EXPECT_NEAR(s.environment.sun->direction.y, 1.0, 1e-12);
  EXPECT_NEAR(s.environment.sun->angular_radius_deg, 0.25, 0);
  EXPECT_NEAR(s.environment.sun->radiance.y, 2e6, 1e-6);
  EXPECT_NEAR(s.environment.constant->z, 2.0, 0);
}

TEST(Generators, DirectionMap) {
  testing::TempDir dir;
  const auto files = generate("direction-map", dir.path(), small("direction-map"));
  const Imported s = load(dir / "scene.json");
  ASSERT_TRUE(s.desc.environment.file.has_value());
  const image::Image map = image::read_image(*s.desc.environment.file);
  EXPECT_EQ(map.width, 64);
  EXPECT_EQ(map.height, 32);
  EXPECT_FALSE(s.desc.ground.has_value());
  ASSERT_EQ(s.loaded.meshes.size(), 2u);
  for (const auto& m : s.loaded.meshes) EXPECT_EQ(m.triangles.size(), 20480u);
  ASSERT_EQ(s.loaded.materials.size(), 2u);
  EXPECT_EQ(s.desc.camera.position, glm::dvec3(0.0));
  EXPECT_EQ(s.desc.camera.target, glm::dvec3(1, 0, 0));
}

TEST(Generators, Furnace) {
  testing::TempDir dir;
  generate("furnace", dir.path(), small("furnace"));
  const Imported s = load(dir / "scene.json");
  ASSERT_EQ(s.loaded.meshes.size(), 1u);
  // Faceted: three vertices per face, which the importer must not weld (their normals differ).
  EXPECT_EQ(s.loaded.meshes[0].triangles.size(), 1280u);
  EXPECT_EQ(s.loaded.meshes[0].vertex_count(), 3840u);
  EXPECT_FALSE(s.desc.ground.has_value());
  ASSERT_TRUE(s.desc.environment.constant.has_value());
  EXPECT_EQ(*s.desc.environment.constant, glm::dvec3(1.0));
  EXPECT_FALSE(s.desc.environment.sun.has_value());
  EXPECT_FALSE(s.desc.environment.file.has_value());
  const scene::Material& m = s.desc.materials.at("white");
  EXPECT_EQ(m.type, scene::MaterialType::kLambert);
  EXPECT_EQ(m.base_color, glm::dvec3(1.0));
}

TEST(Generators, TexturedFloor) {
  testing::TempDir dir;
  const auto files = generate("textured-floor", dir.path(), small("textured-floor"));
  std::set<std::string> written;
  for (const auto& f : files) written.insert(f.path.filename().string());
  EXPECT_EQ(written,
            (std::set<std::string>{"scene.json", "sky.exr", "sphere.ply", "tiles_base_color.png",
                                   "tiles_metallic_roughness.png"}));
  const Imported s = load(dir / "scene.json");
  ASSERT_EQ(s.loaded.meshes.size(), 2u);
  const pipeline::TriangleMesh& ground = s.loaded.meshes[1];
  EXPECT_TRUE(ground.is_ground);
  EXPECT_EQ(ground.uvs.size(), ground.vertex_count());
  const pipeline::ResolvedMaterial& tiles = s.loaded.materials[ground.material];
  EXPECT_TRUE(tiles.spatially_varying());
  ASSERT_TRUE(tiles.base_color);
  ASSERT_TRUE(tiles.metallic_roughness);
  EXPECT_EQ(tiles.base_color->width, 16);
  EXPECT_FALSE(s.loaded.materials[s.loaded.meshes[0].material].spatially_varying());
  EXPECT_NEAR(min_y(s.loaded.meshes[0]), 0.0, 1e-6);
}

TEST(Generators, FloorTilesAndMaps) {
  testing::TempDir dir;
  EXPECT_EQ(generate("floor-tiles", dir / "t", small("floor-tiles")).size(), 2u);
  EXPECT_TRUE(fs::exists(dir / "t" / "tiles_base_color.png"));
  for (const char* name : {"constant", "sun-sky", "direction"}) {
    const fs::path f = dir / (std::string(name) + ".exr");
    const auto files = generate(name, f, small(name));
    ASSERT_EQ(files.size(), 1u);
    EXPECT_EQ(files[0].role, "environment");
    const image::Image m = image::read_image(f);
    EXPECT_EQ(m.width, 32) << name;
    EXPECT_EQ(m.height, 16) << name;
    EXPECT_EQ(image::read_image_metadata(f).at("generator"),
              "trillium generate " + std::string(name));
  }
  EXPECT_THROW(generate("sun-sky", dir / "sky.png", {}), std::invalid_argument);
}

TEST(Generators, OptionsThatDoNotApplyAreErrors) {
  testing::TempDir dir;
  GenerateOptions o;
  o.ratio = 10.0;
  try {
    generate("furnace", dir.path(), o);
    FAIL() << "furnace took --ratio";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "furnace: --ratio does not apply (furnace takes --size)");
  }
  o = {};
  o.radiance = glm::dvec3(1.0);
  EXPECT_THROW(generate("sun-sky", dir / "s.exr", o), std::invalid_argument);
  o = {};
  o.size = glm::ivec2(0, 4);
  EXPECT_THROW(generate("furnace", dir.path(), o), std::invalid_argument);
  o = {};
  o.size = glm::ivec2(16, 8);
  EXPECT_THROW(generate("floor-tiles", dir.path(), o), std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir.path())) << "a refused generator wrote something";
}

TEST(Generators, SameBytesEveryTimeAndAnyThreads) {
  testing::TempDir dir;
  for (const char* name : {"sphere-box", "direction-map", "furnace", "textured-floor"}) {
    GenerateOptions a = small(name), b = small(name);
    a.threads = 1;
    b.threads = 2;
    const auto fa = generate(name, dir / (std::string(name) + "_a"), a);
    const auto fb = generate(name, dir / (std::string(name) + "_b"), b);
    ASSERT_EQ(fa.size(), fb.size());
    for (size_t i = 0; i < fa.size(); ++i)
      EXPECT_EQ(testing::slurp(fa[i].path), testing::slurp(fb[i].path)) << fa[i].path;
  }
}

}  // namespace
}  // namespace trillium::generate
