// Streams an equirectangular environment map (docs/design.md §1) to an OpenEXR file, a block of
// rows at a time, so a 16384 x 8192 map never sits in memory: at most `rows_per_block` rows of
// RGB float32 (W * rows * 12 bytes; 16384 wide and 64 rows: 12 MiB) are held at once.
//
// File layout: scanline EXR, channels R G B as FLOAT (a sun of 10^6 times a sky of 1 overflows
// half floats), ZIP compression (16-row blocks), increasing Y (row 0 at the top), the given
// string metadata as header attributes. Written to a temporary file beside the target and renamed
// when complete, so an interrupted write leaves no partial map.
//
// Rows are produced by `fill(row, rgb)` (rgb: width * 3 floats, interleaved), called once per
// row, in parallel on up to `threads` worker threads (0: all cores) within each block. fill must
// be a pure function of the row, so the bytes do not depend on the thread count; it may throw
// (the write is then abandoned and the exception rethrown).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>

#include "format/image/image.h"

namespace trillium::generate {

using RowFill = std::function<void(int row, std::span<float> rgb)>;

struct StreamOptions {
  int rows_per_block = 64;
  int threads = 0;
  // Called after each block with the number of rows written so far (from the calling thread).
  std::function<void(int rows_done)> progress;
};

void write_environment_exr(const std::filesystem::path& file, int width, int height,
                           const RowFill& fill, const image::Metadata& metadata = {},
                           const StreamOptions& options = {});

}  // namespace trillium::generate
