#include "format/container/buffer_codec.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include <xxhash.h>
#include <zstd.h>

namespace trillium::format {

uint64_t checksum_xxh3(std::span<const uint8_t> bytes) {
  return XXH3_64bits(bytes.data(), bytes.size());
}

std::string checksum_hex(uint64_t checksum) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(checksum));
  return buf;
}

bool parse_checksum_hex(std::string_view s, uint64_t* out) {
  if (s.size() != 16) return false;
  uint64_t v = 0;
  for (char c : s) {
    int d;
    if (c >= '0' && c <= '9') {
      d = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      d = c - 'a' + 10;
    } else {
      return false;
    }
    v = (v << 4) | static_cast<uint64_t>(d);
  }
  *out = v;
  return true;
}

std::string_view compression_name(Compression c) {
  return c == Compression::kZstd ? "zstd" : "none";
}
std::string_view filter_name(Filter f) {
  return f == Filter::kByteShuffle ? "byteShuffle" : "none";
}

bool parse_compression(std::string_view s, Compression* out) {
  if (s == "none") {
    *out = Compression::kNone;
  } else if (s == "zstd") {
    *out = Compression::kZstd;
  } else {
    return false;
  }
  return true;
}

bool parse_filter(std::string_view s, Filter* out) {
  if (s == "none") {
    *out = Filter::kNone;
  } else if (s == "byteShuffle") {
    *out = Filter::kByteShuffle;
  } else {
    return false;
  }
  return true;
}

// A trailing partial element (size not a multiple of k) is copied unchanged.
void byte_shuffle(std::span<const uint8_t> in, size_t k, std::span<uint8_t> out) {
  const size_t n = in.size() / k;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < k; ++j) out[j * n + i] = in[i * k + j];
  }
  std::copy(in.begin() + static_cast<std::ptrdiff_t>(n * k), in.end(),
            out.begin() + static_cast<std::ptrdiff_t>(n * k));
}

void byte_unshuffle(std::span<const uint8_t> in, size_t k, std::span<uint8_t> out) {
  const size_t n = in.size() / k;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < k; ++j) out[i * k + j] = in[j * n + i];
  }
  std::copy(in.begin() + static_cast<std::ptrdiff_t>(n * k), in.end(),
            out.begin() + static_cast<std::ptrdiff_t>(n * k));
}

std::vector<uint8_t> zstd_compress(std::span<const uint8_t> in, int level) {
  std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> ctx(ZSTD_createCCtx(), &ZSTD_freeCCtx);
  if (!ctx) throw std::bad_alloc();
  ZSTD_CCtx_setParameter(ctx.get(), ZSTD_c_compressionLevel, level);
  ZSTD_CCtx_setParameter(ctx.get(), ZSTD_c_checksumFlag, 1);
  ZSTD_CCtx_setParameter(ctx.get(), ZSTD_c_contentSizeFlag, 1);
  std::vector<uint8_t> out(ZSTD_compressBound(in.size()));
  const size_t n = ZSTD_compress2(ctx.get(), out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n)) {
    throw std::runtime_error(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  out.resize(n);
  return out;
}

bool zstd_decompress(std::span<const uint8_t> in, uint64_t expected_size, std::vector<uint8_t>* out,
                     std::string* reason) {
  const unsigned long long declared = ZSTD_getFrameContentSize(in.data(), in.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR) {
    *reason = "not a Zstandard frame";
    return false;
  }
  if (declared == ZSTD_CONTENTSIZE_UNKNOWN) {
    // The format asks for the content size (a frame without it could make the decoder size its
    // window from the frame's own claim, not from decodedByteLength).
    *reason = "the Zstandard frame does not declare its content size";
    return false;
  }
  if (declared != expected_size) {
    *reason = "frame content size " + std::to_string(declared) +
              " differs from decodedByteLength " + std::to_string(expected_size);
    return false;
  }
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  if (!ctx) throw std::bad_alloc();
  // Bound the decoder's window by the output it may produce (at least zstd's minimum of 2^10,
  // at most 2^27), so a frame cannot make it reserve more than decodedByteLength needs: a writer's
  // frame of known content size has a window no larger than that size rounded up to a power of 2.
  int window_log = 10;
  while (window_log < 27 && (uint64_t{1} << window_log) < expected_size) ++window_log;
  ZSTD_DCtx_setParameter(ctx.get(), ZSTD_d_windowLogMax, window_log);
  out->clear();
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  constexpr size_t kChunk = size_t{1} << 20;
  size_t produced = 0;
  size_t last = 1;
  while (true) {
    // Grow geometrically, never past expected_size + 1 (one extra byte detects overlong data).
    const size_t want = static_cast<size_t>(
        std::min<uint64_t>(expected_size + 1, std::max<uint64_t>(produced + kChunk, produced * 2)));
    if (want > out->size()) out->resize(want);
    ZSTD_outBuffer output{out->data(), out->size(), produced};
    last = ZSTD_decompressStream(ctx.get(), &output, &input);
    if (ZSTD_isError(last)) {
      *reason = std::string("corrupt Zstandard frame: ") + ZSTD_getErrorName(last);
      return false;
    }
    produced = output.pos;
    if (produced > expected_size) {
      *reason = "frame holds more than decodedByteLength " + std::to_string(expected_size);
      return false;
    }
    if (last == 0) break;  // frame complete
    if (input.pos == input.size && output.pos < output.size) {
      *reason = "Zstandard frame is truncated";
      return false;
    }
  }
  if (input.pos != input.size) {
    *reason = "bytes after the Zstandard frame";
    return false;
  }
  if (produced != expected_size) {
    *reason = "frame holds " + std::to_string(produced) + " bytes, decodedByteLength says " +
              std::to_string(expected_size);
    return false;
  }
  out->resize(produced);
  return true;
}

}  // namespace trillium::format
