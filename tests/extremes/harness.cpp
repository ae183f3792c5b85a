#include "tests/extremes/harness.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "format/scene/scene.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/scene/resident_scene.h"
#include "tests/support/run_command.h"

namespace trillium::extremes {

std::string tool(const std::string& name) {
  return std::string(TRILLIUM_BINARY_DIR) + "/bin/" + name;
}

Result run(const std::string& command) {
  const testing::CommandResult c = testing::run_command(command, true);
  return {c.status, c.out};
}

TempDir::TempDir(const std::string& name)
    : ScratchDir(
          At{fs::temp_directory_path() / fmt::format("trillium-extremes-{}-{}", name, getpid())}) {}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream f(file, std::ios::binary);
  f << text;
  if (!f) throw std::runtime_error("cannot write " + file.string());
}

std::string quad_obj(double h, bool texcoords, bool normals) {
  std::string s = fmt::format("v {0} 0 {0}\nv {1} 0 {0}\nv {1} 0 {1}\nv {0} 0 {1}\n", -h, h);
  if (texcoords) s += "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n";
  if (normals) s += "vn 0 1 0\n";
  auto corner = [&](int i) {
    if (texcoords && normals) return fmt::format("{0}/{0}/1", i);
    if (texcoords) return fmt::format("{0}/{0}", i);
    if (normals) return fmt::format("{0}//1", i);
    return std::to_string(i);
  };
  s += "f " + corner(1) + " " + corner(4) + " " + corner(3) + " " + corner(2) + "\n";
  return s;
}

std::string box_obj(double h) {
  std::string s;
  const double c[8][3] = {{-h, 0, -h},     {h, 0, -h},     {h, 0, h},     {-h, 0, h},
                          {-h, 2 * h, -h}, {h, 2 * h, -h}, {h, 2 * h, h}, {-h, 2 * h, h}};
  for (const auto& v : c) s += fmt::format("v {} {} {}\n", v[0], v[1], v[2]);
  s += "vn 0 -1 0\nvn 0 1 0\nvn 0 0 1\nvn 0 0 -1\nvn 1 0 0\nvn -1 0 0\n";
  // Counter-clockwise seen from outside (checked by the cross products of the first edges).
  const int quads[6][4] = {{1, 2, 3, 4}, {5, 8, 7, 6}, {4, 3, 7, 8},
                           {2, 1, 5, 6}, {3, 2, 6, 7}, {1, 4, 8, 5}};
  for (int f = 0; f < 6; ++f) {
    const int n = f + 1;
    s += fmt::format("f {}//{} {}//{} {}//{} {}//{}\n", quads[f][0], n, quads[f][1], n, quads[f][2],
                     n, quads[f][3], n);
  }
  return s;
}

void write_scene(const fs::path& file, const SceneSpec& s) {
  std::string meshes;
  for (const std::string& m : s.meshes) {
    const size_t a = m.find('|'), b = m.rfind('|');
    if (!meshes.empty()) meshes += ",\n";
    meshes += fmt::format(R"(    {{"file": "{}", "material": "{}", "transform": {{"scale": {}}}}})",
                          m.substr(0, a), m.substr(a + 1, b - a - 1), m.substr(b + 1));
  }
  write_text(file, fmt::format(R"({{
  "meshes": [
{}
  ],
  "materials": {},
  "camera": {},
  "image": {{"width": {}, "height": {}}},
  "environment": {}
}}
)",
                               meshes, s.materials, s.camera, s.width, s.height, s.environment));
}

image::Image render_runtime(const fs::path& object, const fs::path& light, const fs::path& scene,
                            runtime::ShadingMode mode, int ssaa) {
  const scene::Scene sc = scene::load_scene(scene);
  runtime::ResidentScene rs = runtime::load_resident_scene(object.string(), {light.string()});
  cpu::CpuEvaluator eval(rs);
  runtime::ShadingOptions o;
  o.mode = mode;
  o.background = runtime::Background::kBlack;
  o.env_rotation_deg = sc.environment.rotation_deg;
  o.intensity = sc.environment.intensity;
  runtime::ImageSpec spec;
  spec.ssaa = ssaa;
  spec.width = sc.width;
  spec.height = sc.height;
  spec.camera.position = sc.camera.position;
  spec.camera.target = sc.camera.target;
  spec.camera.up = sc.camera.up;
  spec.camera.fov_y_deg = sc.camera.fov_y_deg;
  return eval.render(o, spec);
}

Outcome bake_light_compare(const TempDir& dir, const fs::path& scene, const std::string& bake_args,
                           const std::string& light_args, int spp, int ssaa) {
  const fs::path obj = dir / "object.glb", light = dir / "light.glb", ref = dir / "reference.exr";
  // The tolerances here were measured with sparse budgets: without a budget flag, 128 kept nodes
  // (not the bake's default preset, a dense level-1 projection).
  const bool budget = bake_args.find("--coeffs") != std::string::npos ||
                      bake_args.find("--dense") != std::string::npos ||
                      bake_args.find("--error") != std::string::npos;
  const std::string args = budget ? bake_args : bake_args + " --coeffs 128";
  for (const std::string& cmd :
       {fmt::format("{} bake {} -o {} -q --threads 2 {}", tool("trillium"), scene.string(),
                    obj.string(), args),
        fmt::format("{} light {} -o {} -q --threads 2 {}", tool("trillium"), scene.string(),
                    light.string(), light_args),
        fmt::format("{} reference {} -o {} -q --threads 2 --spp {}", tool("trillium"),
                    scene.string(), ref.string(), spp)}) {
    const Result r = run(cmd);
    if (r.rc != 0)
      throw std::runtime_error(cmd + " failed (" + std::to_string(r.rc) + "): " + r.output);
  }
  Outcome o;
  o.runtime = render_runtime(obj, light, scene, runtime::ShadingMode::kWaveletLookup, ssaa);
  o.reference = image::read_image(ref);
  o.report = metrics::compare(o.runtime, o.reference);
  return o;
}

bool all_finite(const image::Image& img) {
  for (float v : img.data)
    if (!std::isfinite(v)) return false;
  return true;
}

double covered_mean(const image::Image& img, int c) {
  double sum = 0;
  size_t n = 0;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.channels == 4 && img.at(x, y, 3) < 1.0f) continue;
      sum += img.at(x, y, c);
      ++n;
    }
  }
  return n ? sum / double(n) : 0.0;
}

std::string describe(const metrics::Report& r) {
  return fmt::format(
      "relmse {:.3e}, mean ratio {:.5f} ({:.5g} / {:.5g}), psnr {:.2f} dB over {} pixels", r.relmse,
      r.mean_ratio, r.mean_test_rgb, r.mean_reference_rgb, r.psnr_db, r.pixels);
}

}  // namespace trillium::extremes
