// atlas_report: builds the atlas of mesh files (OFF, PLY, OBJ: read and cleaned by the importer,
// in file coordinates) at given resolutions and prints what the issue asks to measure (build
// time, charts, utilization, density ratio), as text or --json. Not a test: the figures of the
// closing note come from it.
//
//   atlas_report MESH... [--res 256,512,1024] [--density D] [--subdiv S] [--threads N]
//                [--image PREFIX] [--json]
//
// --image writes PREFIX<mesh>-<res>.png: charts in hashed colours (covered texels bright, gutter
// texels dark, empty texels black).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>

#include "pipeline/import/scene_import.h"
#include "pipeline/parameterize/atlas.h"
#include "pipeline/subdivide/subdivide.h"

namespace {

using trillium::pipeline::TriangleMesh;
namespace pz = trillium::pipeline::parameterize;

void write_png(const pz::Atlas& a, const std::filesystem::path& path) {
  std::vector<unsigned char> rgb(static_cast<size_t>(a.width) * a.height * 3, 0);
  for (size_t t = 0; t < a.texel_sample.size(); ++t) {
    const uint32_t s = a.texel_sample[t];
    if (s == pz::kNoSample) continue;
    const pz::TexelSample& smp = a.samples[s];
    uint32_t h = (smp.chart + 1) * 2654435761u;
    const float scale = smp.kind == pz::TexelKind::kCovered ? 1.0f : 0.35f;
    for (int k = 0; k < 3; ++k) {
      rgb[3 * t + k] = static_cast<unsigned char>((80 + (h & 0xff) * 175 / 255) * scale);
      h >>= 8;
    }
  }
  // Row 0 (uv.y = 0) at the bottom of the picture, as a texture viewer shows it.
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int stride = static_cast<int>(a.width) * 3;
  if (!stbi_write_png(tmp.c_str(), static_cast<int>(a.width), static_cast<int>(a.height), 3,
                      rgb.data() + static_cast<size_t>(a.height - 1) * stride, -stride))
    throw std::runtime_error(tmp.string() + ": write failed");
  std::filesystem::rename(tmp, path);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"atlas_report: atlas statistics of mesh files"};
  std::vector<std::string> files;
  std::vector<int> resolutions = {256, 512, 1024};
  double density = 0.0;
  int subdiv = 0, threads = 0;
  std::string image;
  bool json = false;
  app.add_option("meshes", files, "OFF, PLY or OBJ files")->required()->check(CLI::ExistingFile);
  app.add_option("--res", resolutions, "atlas resolutions (square)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--density", density, "texels per metre (instead of --res)")
      ->capture_default_str();
  app.add_option("--subdiv", subdiv, "Loop levels applied first")->capture_default_str();
  app.add_option("--threads", threads, "worker threads (0: all)")->capture_default_str();
  app.add_option("--image", image, "write <prefix><mesh>-<res>.png chart images");
  app.add_flag("--json", json, "print JSON");
  CLI11_PARSE(app, argc, argv);

  try {
    nlohmann::json report = nlohmann::json::array();
    for (const std::string& file : files) {
      TriangleMesh mesh = trillium::pipeline::read_mesh_file(file);
      trillium::pipeline::ImportReport::Entry entry;
      trillium::pipeline::clean_mesh(mesh, entry);
      if (subdiv > 0) {
        trillium::pipeline::subdivide::SubdivisionReport sr;
        sr.entries.emplace_back();
        mesh = trillium::pipeline::subdivide::subdivide_mesh(mesh, subdiv, &sr.entries.back());
        if (!json) std::printf("%s", sr.summary().c_str());
      }
      const std::vector<int> list = density > 0.0 ? std::vector<int>{0} : resolutions;
      for (int res : list) {
        pz::AtlasOptions opt;
        opt.resolution = res;
        opt.texels_per_metre = density;
        opt.threads = threads;
        const pz::Atlas a = pz::build_atlas(mesh, opt);
        const pz::AtlasStats& s = a.stats;
        if (json) {
          report.push_back({{"mesh", mesh.name},
                            {"faces", mesh.triangles.size()},
                            {"width", a.width},
                            {"height", a.height},
                            {"texels_per_unit", a.texels_per_metre},
                            {"charts", s.charts},
                            {"grown_charts", s.grown_charts},
                            {"utilization", s.utilization},
                            {"claimed", s.claimed},
                            {"covered_texels", s.covered_texels},
                            {"gutter_texels", s.gutter_texels},
                            {"density_ratio", s.density_ratio},
                            {"faces_with_covered_texel", s.faces_with_covered_texel},
                            {"max_tangent_alignment", s.max_tangent_alignment},
                            {"contact_margin_texels", s.contact_margin_texels},
                            {"segmentation_passes", s.segmentation_passes},
                            {"packing_attempts", s.packing_attempts},
                            {"seconds", s.seconds}});
        } else {
          std::printf("%s\n", fmt::format("{}x{}, {} faces: {}", a.width, a.height,
                                          mesh.triangles.size(), s.summary(mesh.name))
                                  .c_str());
        }
        if (!image.empty())
          write_png(a, fmt::format("{}{}-{}.png", image,
                                   std::filesystem::path(file).stem().string(), a.width));
      }
    }
    if (json) std::printf("%s\n", report.dump(1).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "atlas_report: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
