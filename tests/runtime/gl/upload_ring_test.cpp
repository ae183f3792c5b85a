// The upload ring: bytes written on the worker thread arrive intact, in order, through wraps,
// chunking, stalls, texture rows and writer failures.
#include <algorithm>
#include <cstring>
#include <future>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/gl/upload_ring.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl {
namespace {

using testing::GlTest;

std::vector<std::byte> random_bytes(std::mt19937& rng, size_t n) {
  std::vector<std::byte> v(n);
  std::uniform_int_distribution<int> b(0, 255);
  for (auto& x : v) x = std::byte(b(rng));
  return v;
}

TEST_F(GlTest, UploadRingDeliversEveryByteInOrderThroughWrapsAndStalls) {
  std::mt19937 rng(7);
  const size_t dst_size = 1 << 20;
  Buffer dst(dst_size, GL_DYNAMIC_STORAGE_BIT);
  std::vector<std::byte> shadow(dst_size, std::byte{0});
  dst.write(0, shadow.data(), shadow.size());

  UploadRing ring(64 << 10);  // 16 KiB chunks: most uploads split, the ring wraps often
  const std::thread::id gl_thread = std::this_thread::get_id();
  std::atomic<int> on_gl_thread{0};
  std::uniform_int_distribution<size_t> size(0, 50 << 10);
  std::vector<UploadTicket> tickets;
  for (int k = 0; k < 200; ++k) {
    const size_t n = size(rng);
    const size_t offset = std::uniform_int_distribution<size_t>(0, dst_size - n)(rng);
    auto data = std::make_shared<std::vector<std::byte>>(random_bytes(rng, n));
    std::copy(data->begin(), data->end(), shadow.begin() + std::ptrdiff_t(offset));
    tickets.push_back(
        ring.upload_buffer(dst, offset, n, [&, data](std::span<std::byte> out, size_t at) {
          if (std::this_thread::get_id() == gl_thread) ++on_gl_thread;
          ASSERT_LE(at + out.size(), data->size());
          std::memcpy(out.data(), data->data() + at, out.size());
        }));
    if (k % 7 == 0) ring.pump();
  }
  for (size_t k = 1; k < tickets.size(); ++k) EXPECT_EQ(tickets[k], tickets[k - 1] + 1);
  ring.finish();
  EXPECT_EQ(ring.issued_through(), tickets.back());
  EXPECT_EQ(ring.bytes_in_flight(), 0u);
  EXPECT_EQ(on_gl_thread.load(), 0) << "writers must run on the worker thread";
  EXPECT_GT(ring.stats().stalls, 0u) << "the test should have filled the ring";
  EXPECT_GT(ring.stats().chunks, ring.stats().uploads / 2);
  const std::vector<std::byte> got = dst.read_all<std::byte>();
  EXPECT_TRUE(got == shadow) << "destination differs from the uploads applied in order";
}

TEST_F(GlTest, UploadRingDataIsVisibleOnceIssued) {
  Buffer dst(4096, GL_DYNAMIC_STORAGE_BIT);
  UploadRing ring(1 << 16);
  std::vector<std::byte> v(4096);
  for (size_t i = 0; i < v.size(); ++i) v[i] = std::byte(i * 37 + 11);
  const UploadTicket t = ring.upload_buffer(dst, 0, v);
  while (!ring.issued(t)) ring.pump();
  // Every GL command issued after the copy sees it (here a readback).
  EXPECT_TRUE(dst.read_all<std::byte>() == v);
}

TEST_F(GlTest, UploadRingFillsTextureLevelsByRowChunks) {
  const int w = 64, h = 300;
  Texture2D tex(w, h, GL_RGBA32F, 2);
  std::vector<float> texels(size_t(w) * h * 4);
  for (size_t i = 0; i < texels.size(); ++i) texels[i] = float(i) * 0.25f - 1000.0f;
  UploadRing ring(64 << 10);  // chunk 16 KiB = 16 rows of 1 KiB
  const size_t row = size_t(w) * 4 * sizeof(float);
  ring.upload_texture(
      tex, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, row, [&](std::span<std::byte> out, size_t first_row) {
        std::memcpy(out.data(), reinterpret_cast<const std::byte*>(texels.data()) + first_row * row,
                    out.size());
      });
  // A sub-region of level 1.
  std::vector<float> patch(5 * 3 * 4, 42.0f);
  ring.upload_texture(
      tex, 1, 2, 7, 5, 3, GL_RGBA, GL_FLOAT, 5 * 4 * sizeof(float),
      [&](std::span<std::byte> out, size_t) { std::memcpy(out.data(), patch.data(), out.size()); });
  ring.finish();
  EXPECT_GT(ring.stats().chunks, 10u);
  std::vector<float> got(texels.size());
  tex.read(0, GL_RGBA, GL_FLOAT, got.data(), got.size() * sizeof(float));
  EXPECT_TRUE(got == texels);
  std::vector<float> level1(size_t(w / 2) * (h / 2) * 4);
  tex.read(1, GL_RGBA, GL_FLOAT, level1.data(), level1.size() * sizeof(float));
  EXPECT_EQ(level1[(size_t(8) * (w / 2) + 3) * 4 + 2], 42.0f);
  EXPECT_THROW(ring.upload_texture(tex, 0, 0, 0, w, h, GL_RGBA, GL_FLOAT, row + 4,
                                   [](std::span<std::byte>, size_t) {}),
               GlError);
}

TEST_F(GlTest, UploadRingRethrowsAWritersExceptionAndKeepsWorking) {
  Buffer dst(1024, GL_DYNAMIC_STORAGE_BIT);
  std::vector<std::byte> zeros(1024, std::byte{0});
  dst.write(0, zeros.data(), zeros.size());
  UploadRing ring(1 << 16);
  ring.upload_buffer(dst, 0, 16, [](std::span<std::byte>, size_t) {
    throw std::runtime_error("decoder failed at byte 12");
  });
  try {
    ring.finish();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "decoder failed at byte 12");
  }
  EXPECT_EQ(ring.bytes_in_flight(), 0u);
  std::vector<std::byte> ones(32, std::byte{1});
  ring.upload_buffer(dst, 100, ones);
  ring.finish();
  const auto got = dst.read_all<std::byte>();
  EXPECT_EQ(got[0], std::byte{0});  // the failed upload left the destination alone
  EXPECT_EQ(got[100], std::byte{1});
  EXPECT_EQ(got[131], std::byte{1});
  EXPECT_THROW(ring.upload_buffer(dst, 1000, ones), GlError);  // outside the destination
}

TEST_F(GlTest, TryUploadRefusesInsteadOfBlockingWhenTheRingIsFull) {
  Buffer dst(1 << 16, GL_DYNAMIC_STORAGE_BIT);
  UploadRing ring(16 << 10);  // 4 KiB chunks
  std::promise<void> release;
  std::shared_future<void> gate = release.get_future().share();
  // Four chunk-sized uploads whose writers wait: the ring cannot recycle anything.
  for (int k = 0; k < 3; ++k) {
    auto t = ring.try_upload_buffer(dst, size_t(k) * 4096, 4096,
                                    [gate](std::span<std::byte> out, size_t) {
                                      gate.wait();
                                      std::memset(out.data(), 0x5a, out.size());
                                    });
    EXPECT_TRUE(t.has_value()) << k;
  }
  EXPECT_FALSE(
      ring.try_upload_buffer(dst, 3 * 4096, 8192, [](std::span<std::byte>, size_t) {}).has_value());
  release.set_value();
  ring.finish();
  const auto got = dst.read_all<uint8_t>();
  EXPECT_EQ(got[0], 0x5a);
  EXPECT_EQ(got[3 * 4096 - 1], 0x5a);
}

}  // namespace
}  // namespace trillium::gl
