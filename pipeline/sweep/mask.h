// Which pixels the sweep scores when it is asked for the meshes alone (`--score-on meshes`).
//
//   interior_mask(coverage, erode)   a 1-channel image: 1 where the coverage image's A is 1 (every
//                                    camera sample of the pixel hit geometry) and so are the A of
//                                    every pixel within `erode` steps (4-neighbour), else 0.
//
// The sweep renders the coverage with `trillium reference --no-ground`, so A is 1 on the meshes
// alone, and erodes by 2 pixels, as the goldens' interior masks keep their pixels more than 2 px
// from a silhouette (tests/data/golden/README.md): edge pixels depend on the pixel filter, not on
// what a setting trades.
#pragma once

#include <cstddef>

#include "format/image/image.h"

namespace trillium::sweep {

image::Image interior_mask(const image::Image& coverage, int erode);

// The pixels a mask keeps (value > 0.5).
size_t mask_pixels(const image::Image& mask);

}  // namespace trillium::sweep
