#include "samples/player/frame_output.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "format/image/tonemap.h"

namespace trillium::player {

std::string write_frame(const std::filesystem::path& out, const image::Image& linear,
                        const runtime::ShadingOptions& shading, int ssaa,
                        const std::string& software) {
  image::Metadata meta = {{"software", software},
                          {"mode", std::string(runtime::shading_mode_name(shading.mode))},
                          {"content", "RGB linear radiance, A coverage"},
                          {"tonemap", std::string(image::tone_mapper_name(shading.tone_mapper))},
                          {"exposure", fmt::format("{}", shading.exposure_stops)},
                          {"ssaa", std::to_string(ssaa)}};
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != ".exr" && ext != ".png") {
    throw std::invalid_argument(
        fmt::format("--out {}: expected a .png or .exr file", out.string()));
  }
  std::string preview;
  if (ext == ".exr") {
    image::write_exr(out, linear, meta);
    preview = std::filesystem::path(out).replace_extension(".png").string();
  }
  meta["transfer"] = "sRGB";
  meta["content"] = "tone-mapped sRGB preview";
  image::write_png(ext == ".png" ? out : std::filesystem::path(preview),
                   image::tonemap_to_display(linear, shading.tone_mapper, shading.exposure_stops),
                   meta);
  return preview;
}

}  // namespace trillium::player
