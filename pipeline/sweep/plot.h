// The sweep's plots (error vs frame time, error vs size, and error vs level) as SVG and PNG from
// one list of primitives, so both files show the same picture: log-log axes with decade ticks
// and labels (or a linear x axis of integers), one marker shape per kind (prt circle, sh square,
// ibl triangle, mc diamond), the Pareto front as a dashed step line through ringed points, the
// paper's configuration in a gold ring, curves joining a series' points, a legend, and
// optionally a floor line (what the truth's noise lets the sweep see). The PNG is
// rasterised here (2x supersampled, text from stb_easy_font) and written with format/image; both
// files are written atomically.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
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

// A curve: its points joined in x order, one colour per series, named in the legend.
struct PlotSeries {
  std::string label;
  std::vector<std::pair<double, double>> points;  // (x, y), y > 0
};

struct PlotSpec {
  std::string title, x_label, y_label;
  std::vector<PlotPoint> points;
  // Curves (the convergence plot). With series the legend names them instead of the kinds.
  std::vector<PlotSeries> series;
  bool log_x = true;  // false: a linear x axis with a tick at every integer (levels)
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
