// The scale (or, with a density target, the size) at which the charts pack into the atlas
// (internal to parameterize/).
#pragma once

#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "pipeline/parameterize/chart_layout.h"
#include "pipeline/parameterize/packer.h"

namespace trillium::pipeline::parameterize {

// A chart's footprint at a scale, and its crop (the bounding box of its claimed texels) as the
// packer's item.
struct Raster {
  Footprint fp;
  int crop_x = 0, crop_y = 0;
  PackItem item;
};

Raster make_raster(const ChartLayout& layout, uint32_t chart, double s);

struct Fit {
  double s = 0.0;  // texels per metre
  int width = 0, height = 0;
  std::vector<Raster> rasters;  // per chart
  std::vector<Placement> placements;
  int attempts = 0;  // packings tried
};

// The largest scale (to 0.3%) whose charts pack into resolution x resolution. Packing is not
// exactly monotone in the scale, so this is the best fitting scale the bisection saw. Throws
// std::invalid_argument "<name>: a NxN atlas cannot hold its K charts ..." when none fits.
Fit fit_resolution(const ChartLayout& layout, tbb::task_arena& arena, const std::string& name,
                   double projected_area, int resolution);

// The smallest square (a multiple of 4 texels, at most max_resolution) whose side holds the
// charts at scale s. Throws std::invalid_argument when max_resolution is not enough.
Fit fit_density(const ChartLayout& layout, tbb::task_arena& arena, const std::string& name,
                double s, double projected_area, int max_resolution);

}  // namespace trillium::pipeline::parameterize
