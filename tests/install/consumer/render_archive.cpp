// One frame of the CPU evaluator through the installed Trillium::runtime (no GL context needed).
//   render_archive OBJECT.glb LIGHT.glb OUT.exr  ->  "mean R G B coverage C"
#include <cstdio>

#include "format/image/image.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/scene/resident_scene.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s OBJECT.glb LIGHT.glb OUT.exr\n", argv[0]);
    return 2;
  }
  trillium::runtime::ResidentScene scene =
      trillium::runtime::load_resident_scene(argv[1], {argv[2]});
  const trillium::cpu::CpuEvaluator evaluator(scene);
  trillium::runtime::ShadingOptions options;
  options.mode = trillium::runtime::ShadingMode::kPaper;
  trillium::runtime::ImageSpec spec;
  spec.width = spec.height = 16;
  const trillium::image::Image img = evaluator.render(options, spec);
  double sum[4] = {0, 0, 0, 0};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 4; ++c) sum[c] += img.at(x, y, c);
  const double n = double(img.width) * img.height;
  std::printf("mean %.4f %.4f %.4f coverage %.3f\n", sum[0] / n, sum[1] / n, sum[2] / n,
              sum[3] / n);
  trillium::image::write_exr(argv[3], img, {{"software", "trillium consumer"}});
  return 0;
}
