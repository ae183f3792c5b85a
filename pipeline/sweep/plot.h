// The sweep's two plots (error vs frame time, error vs size) as SVG and PNG from one list of
// primitives, so both files show the same picture: log-log axes with decade ticks and labels,
// one marker shape per kind (prt circle, sh square, ibl triangle, mc diamond), the Pareto front
// as a dashed step line through ringed points, the paper's configuration in a gold ring, a
// legend, and optionally a floor line (what the truth's noise lets the sweep see). The PNG is
// rasterised here (2x supersampled, text from stb_easy_font) and written with format/image; both
// files are written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "format/image/image.h"

namespace trillium::sweep {

struct PlotPoint {
  double x = 0.0, y = 0.0;  // > 0 (log axes); others are left out
  std::string label;
  std::string kind;  // prt, sh, ibl, mc
  bool front = false;
  bool paper = false;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotPoint> points;
  // > 0: a dashed horizontal line at this y, labelled floor_label (the sweep's truth's own
  // noise: no setting can be measured below it).
  double floor_y = 0.0;
  std::string floor_label;
  int width = 960, height = 600;
};

std::string plot_svg(const PlotSpec& spec);
// Display-encoded RGB in [0, 1], spec.width x spec.height.
image::Image plot_image(const PlotSpec& spec);
// Writes <stem>.svg and <stem>.png.
void write_plot(const PlotSpec& spec, const std::filesystem::path& stem);

}  // namespace trillium::sweep
