// Writes the analytic test archives (tests/runtime/scene/analytic_scene.h) as files for the
// player's tests and benchmarks: OUT/object.glb, OUT/light.glb (hopf-icosa table + prefiltered
// map), OUT/light-euler.glb (euler-zyz table only), OUT/ground-normal.png (the ground's normal
// map), OUT/env.exr and OUT/scene.json (a scene file with the camera, size and environment).
//   trillium-write-test-archives OUT [--level L] [--k K] [--atlas N]
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "format/container/archive_io.h"
#include "format/image/image.h"
#include "tests/runtime/scene/analytic_scene.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT [--level L] [--k K] [--atlas N]\n", argv[0]);
    return 2;
  }
  trillium::testing::AnalyticSceneOptions o;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const int v = std::stoi(argv[i + 1]);
    if (flag == "--level") {
      o.level = v;
      o.table_level = v;
    } else if (flag == "--k") {
      o.k = size_t(v);
    } else if (flag == "--atlas") {
      o.sphere_atlas = v;
      o.ground_atlas = v;
    } else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 2;
    }
  }
  try {
    const std::filesystem::path out(argv[1]);
    std::filesystem::create_directories(out);
    const trillium::testing::AnalyticScene& a = trillium::testing::analytic_scene(o);
    trillium::format::write_object_archive(out / "object.glb", a.object);
    trillium::format::write_light_archive(out / "light.glb", a.lights[0]);
    trillium::format::write_light_archive(out / "light-euler.glb", a.lights[1]);
    trillium::image::write_png(out / "ground-normal.png", *a.normal_maps[0].image);
    std::ofstream(out / "mesh.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    trillium::image::Image env(8, 4, 3);
    for (float& v : env.data) v = 1.0f;
    trillium::image::write_exr(out / "env.exr", env);
    std::ofstream(out / "scene.json") << R"({"meshes": [{"file": "mesh.obj", "material": "ground"}],
  "materials": {"ground": {"type": "lambert", "albedo": [0.5, 0.5, 0.5],
                           "normal_texture": "ground-normal.png"}},
  "camera": {"position": [1.5, 1.15, 2.1], "target": [0.0, 0.35, 0.0], "up": [0, 1, 0], "fov_y_deg": 50},
  "image": {"width": 80, "height": 60},
  "environment": {"file": "env.exr", "rotation_deg": 35.0, "intensity": 1.25}}
)";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trillium-write-test-archives: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
