#include "pipeline/generate/environment_writer.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "format/io/atomic_file.h"

namespace trillium::generate {

void write_environment_exr(const std::filesystem::path& file, int width, int height,
                           const RowFill& fill, const image::Metadata& metadata,
                           const StreamOptions& options) {
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    throw std::invalid_argument(file.string() + ": map size must be in [1, 65536] per side, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  const int block = std::max(1, options.rows_per_block);
  const int threads = options.threads > 0 ? options.threads : int(tbb::info::default_concurrency());
  tbb::task_arena arena(threads);

  format::write_atomically(file, [&](const std::filesystem::path& tmp) {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.lineOrder() = Imf::INCREASING_Y;
    for (const auto& [key, value] : metadata) header.insert(key, Imf::StringAttribute(value));
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    // OpenEXR compresses the blocks of one writePixels call on its own threads; ZIP blocks are
    // compressed independently, so the bytes do not depend on the thread count.
    Imf::OutputFile out(tmp.c_str(), header, threads);

    std::vector<float> rows(size_t(width) * size_t(std::min(block, height)) * 3);
    for (int y0 = 0; y0 < height; y0 += block) {
      const int n = std::min(block, height - y0);
      // fill() runs in parallel; exceptions reach this thread through parallel_for.
      arena.execute([&] {
        tbb::parallel_for(0, n, [&](int i) {
          fill(y0 + i, std::span<float>(rows.data() + size_t(i) * width * 3, size_t(width) * 3));
        });
      });
      // The slice addresses rows y0 .. y0 + n - 1 of the image in `rows`.
      const Imath::Box2i window(Imath::V2i(0, y0), Imath::V2i(width - 1, y0 + n - 1));
      const size_t x_stride = 3 * sizeof(float), y_stride = size_t(width) * x_stride;
      Imf::FrameBuffer fb;
      const char* names[3] = {"R", "G", "B"};
      for (int c = 0; c < 3; ++c)
        fb.insert(names[c],
                  Imf::Slice::Make(Imf::FLOAT, rows.data() + c, window, x_stride, y_stride));
      out.setFrameBuffer(fb);
      out.writePixels(n);
      if (options.progress) options.progress(y0 + n);
    }
  });
}

}  // namespace trillium::generate
