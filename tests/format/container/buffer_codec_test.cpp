// Checksums, the byte-shuffle filter and the zstd stage, including corrupt and lying frames.
#include "format/container/buffer_codec.h"

#include <numeric>
#include <random>

#include <gtest/gtest.h>
#include <zstd.h>

namespace trillium::format {
namespace {

std::vector<uint8_t> sample(size_t n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<uint8_t> v(n);
  for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>((i / 7) % 13 + (rng() % 3));
  return v;
}

TEST(Checksum, KnownVectorsAndHex) {
  // XXH3-64 of the empty input with seed 0 (the xxHash reference value).
  EXPECT_EQ(checksum_xxh3({}), 0x2D06800538D394C2ull);
  EXPECT_EQ(checksum_hex(0x2D06800538D394C2ull), "2d06800538d394c2");
  uint64_t v = 0;
  EXPECT_TRUE(parse_checksum_hex("2d06800538d394c2", &v));
  EXPECT_EQ(v, 0x2D06800538D394C2ull);
  EXPECT_FALSE(parse_checksum_hex("2D06800538D394C2", &v));  // lowercase only
  EXPECT_FALSE(parse_checksum_hex("2d06800538d394c", &v));
  EXPECT_FALSE(parse_checksum_hex("2d06800538d394cg", &v));
  const std::vector<uint8_t> a = sample(1000, 1);
  std::vector<uint8_t> b = a;
  b[500] ^= 1;
  EXPECT_NE(checksum_xxh3(a), checksum_xxh3(b));
}

TEST(ByteShuffle, IsInvertibleForEveryElementSizeAndLength) {
  for (size_t k : {1u, 2u, 3u, 4u, 8u}) {
    for (size_t n : {0u, 1u, 7u, 64u, 1001u}) {
      const std::vector<uint8_t> in = sample(n, k * 100 + n);
      std::vector<uint8_t> s(n), back(n);
      byte_shuffle(in, k, s);
      byte_unshuffle(s, k, back);
      EXPECT_EQ(back, in) << k << " " << n;
      if (k == 2 && n == 64) {
        EXPECT_EQ(s[0], in[0]);
        EXPECT_EQ(s[1], in[2]);
        EXPECT_EQ(s[32], in[1]);
      }
    }
  }
}

TEST(Zstd, RoundTripsAndRejectsBadFrames) {
  const std::vector<uint8_t> in = sample(100000, 3);
  const std::vector<uint8_t> c = zstd_compress(in, 9);
  EXPECT_LT(c.size(), in.size());
  EXPECT_EQ(zstd_compress(in, 9), c) << "compression must be deterministic";
  std::vector<uint8_t> out;
  std::string why;
  ASSERT_TRUE(zstd_decompress(c, in.size(), &out, &why)) << why;
  EXPECT_EQ(out, in);
  EXPECT_FALSE(zstd_decompress(c, in.size() - 1, &out, &why));
  EXPECT_FALSE(zstd_decompress(c, in.size() + 1, &out, &why));
  // A frame that lies about its size must not make the decoder allocate what it claims.
  EXPECT_FALSE(zstd_decompress(c, uint64_t{1} << 40, &out, &why));
  std::vector<uint8_t> truncated(c.begin(), c.begin() + c.size() / 2);
  EXPECT_FALSE(zstd_decompress(truncated, in.size(), &out, &why));
  std::vector<uint8_t> trailing = c;
  trailing.push_back(0);
  EXPECT_FALSE(zstd_decompress(trailing, in.size(), &out, &why));
  std::vector<uint8_t> flipped = c;
  flipped[c.size() / 2] ^= 0x40;
  EXPECT_FALSE(zstd_decompress(flipped, in.size(), &out, &why));  // content checksum or corruption
  EXPECT_FALSE(zstd_decompress(in, in.size(), &out, &why));       // not a frame
  EXPECT_FALSE(zstd_decompress({}, 0, &out, &why));
}

// Frames without a content size are refused (the format requires it): the decoder would size its
// window from the frame's own claim (up to 128 MiB) instead of decodedByteLength.
TEST(Zstd, RefusesFramesWithoutContentSize) {
  const std::vector<uint8_t> in = sample(50000, 5);
  auto frame = [&](int content_size_flag, const std::vector<uint8_t>& data) {
    ZSTD_CCtx* ctx = ZSTD_createCCtx();
    ZSTD_CCtx_setParameter(ctx, ZSTD_c_contentSizeFlag, content_size_flag);
    ZSTD_CCtx_setParameter(ctx, ZSTD_c_checksumFlag, 1);
    std::vector<uint8_t> out(ZSTD_compressBound(data.size()) + 64);
    ZSTD_outBuffer o{out.data(), out.size(), 0};
    ZSTD_inBuffer i{data.data(), data.size(), 0};
    while (ZSTD_compressStream2(ctx, &o, &i, ZSTD_e_end) != 0) {
    }
    ZSTD_freeCCtx(ctx);
    out.resize(o.pos);
    return out;
  };
  std::vector<uint8_t> out;
  std::string why;
  const std::vector<uint8_t> no_size = frame(0, in);
  EXPECT_EQ(ZSTD_getFrameContentSize(no_size.data(), no_size.size()), ZSTD_CONTENTSIZE_UNKNOWN);
  EXPECT_FALSE(zstd_decompress(no_size, in.size(), &out, &why));
  EXPECT_NE(why.find("content size"), std::string::npos) << why;
  // The same data with its size decodes (the writer's frames have it).
  ASSERT_TRUE(zstd_decompress(frame(1, in), in.size(), &out, &why)) << why;
  EXPECT_EQ(out, in);
}

TEST(Names, ParseWhatTheyPrint) {
  for (Compression c : {Compression::kNone, Compression::kZstd}) {
    Compression back;
    ASSERT_TRUE(parse_compression(compression_name(c), &back));
    EXPECT_EQ(back, c);
  }
  for (Filter f : {Filter::kNone, Filter::kByteShuffle}) {
    Filter back;
    ASSERT_TRUE(parse_filter(filter_name(f), &back));
    EXPECT_EQ(back, f);
  }
  Compression c;
  EXPECT_FALSE(parse_compression("gzip", &c));
}

}  // namespace
}  // namespace trillium::format
