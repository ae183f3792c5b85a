// The bitmap packer (internal): interlocking, no overlap, determinism, failure when full.
#include "pipeline/parameterize/packer.h"

#include <random>

#include <gtest/gtest.h>

namespace trillium::pipeline::parameterize {
namespace {

PackItem item_from(const std::vector<std::string>& rows) {
  // rows[0] is y = 0; '#' is claimed.
  PackItem it;
  it.h = static_cast<int>(rows.size());
  it.w = static_cast<int>(rows[0].size());
  for (const std::string& r : rows) {
    for (char c : r) {
      it.bits.push_back(c == '#');
      it.texels += c == '#';
    }
  }
  return it;
}

// Paints every placed item into a width x height grid; fails on overlap or overflow.
void expect_disjoint(const std::vector<PackItem>& items, const std::vector<Placement>& out,
                     int width, int height) {
  std::vector<int> owner(static_cast<size_t>(width) * height, -1);
  for (size_t i = 0; i < items.size(); ++i) {
    const PackItem& it = items[i];
    for (int y = 0; y < it.h; ++y) {
      for (int x = 0; x < it.w; ++x) {
        if (!it.bits[static_cast<size_t>(y) * it.w + x]) continue;
        const TurnedTexel t = turned_texel(x, y, it.w, it.h, out[i].rotation);
        const int X = t.x + out[i].x, Y = t.y + out[i].y;
        ASSERT_TRUE(X >= 0 && Y >= 0 && X < width && Y < height) << "item " << i;
        int& o = owner[static_cast<size_t>(Y) * width + X];
        ASSERT_EQ(o, -1) << "items " << o << " and " << i << " overlap at " << X << ", " << Y;
        o = static_cast<int>(i);
      }
    }
  }
}

// packer.h's table, by hand for texel (2, 0) of a 3 x 2 item, and each turn a bijection onto the
// turned rectangle (2 x 3 for odd turns).
TEST(Packer, QuarterTurnsFollowTheDocumentedTable) {
  const int w = 3, h = 2;
  const TurnedTexel want[4] = {{2, 0}, {1, 2}, {0, 1}, {0, 0}};
  for (int r = 0; r < 4; ++r) {
    const TurnedTexel t = turned_texel(2, 0, w, h, r);
    EXPECT_EQ(t.x, want[r].x) << "turn " << r;
    EXPECT_EQ(t.y, want[r].y) << "turn " << r;
    const int tw = r % 2 == 0 ? w : h, th = r % 2 == 0 ? h : w;
    std::vector<int> hits(size_t(tw) * th, 0);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const TurnedTexel q = turned_texel(x, y, w, h, r);
        ASSERT_TRUE(q.x >= 0 && q.y >= 0 && q.x < tw && q.y < th) << "turn " << r;
        ++hits[size_t(q.y) * tw + q.x];
      }
    }
    for (int n : hits) EXPECT_EQ(n, 1) << "turn " << r;
  }
}

TEST(Packer, SmallItemsDropIntoTheHolesOfLargeOnes) {
  // A cup 6 wide, 4 high, open at the top, and a 4 x 3 block: the atlas is exactly the cup's
  // size, so the block fits only inside it (a skyline packer would have to put it above).
  const std::vector<PackItem> items = {item_from({"######", "#....#", "#....#", "#....#"}),
                                       item_from({"####", "####", "####"})};
  std::vector<Placement> out;
  ASSERT_TRUE(pack_items(items, 6, 4, out));
  EXPECT_EQ(out[0].x, 0);
  EXPECT_EQ(out[0].y, 0);
  EXPECT_EQ(out[0].rotation, 0);
  EXPECT_EQ(out[1].x, 1);
  EXPECT_EQ(out[1].y, 1);
  expect_disjoint(items, out, 6, 4);
}

TEST(Packer, TurnsItemsToFit) {
  // A 1 x 5 bar in a 5 x 2 atlas next to a 5 x 1 bar must lie down... or stand: 2 wide, 5 high.
  const std::vector<PackItem> items = {item_from({"#####"}), item_from({"#", "#", "#", "#", "#"})};
  std::vector<Placement> out;
  ASSERT_TRUE(pack_items(items, 5, 2, out));
  EXPECT_EQ(out[1].rotation % 2, 1);
  expect_disjoint(items, out, 5, 2);
}

std::vector<PackItem> random_blobs(int count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<PackItem> items;
  for (int i = 0; i < count; ++i) {
    PackItem it;
    it.w = 1 + static_cast<int>(rng() % 40);
    it.h = 1 + static_cast<int>(rng() % 40);
    it.bits.assign(static_cast<size_t>(it.w) * it.h, 0);
    // An ellipse with a notch, so rows and columns have holes.
    for (int y = 0; y < it.h; ++y) {
      for (int x = 0; x < it.w; ++x) {
        const double u = (x + 0.5) / it.w - 0.5, v = (y + 0.5) / it.h - 0.5;
        const bool in = u * u + v * v <= 0.25 && !(std::abs(u) < 0.1 && v > 0.1);
        it.bits[static_cast<size_t>(y) * it.w + x] = in;
        it.texels += in;
      }
    }
    if (it.texels == 0) {
      it.bits[0] = 1;
      it.texels = 1;
    }
    items.push_back(std::move(it));
  }
  return items;
}

TEST(Packer, NeverOverlapsAndIsDeterministic) {
  const std::vector<PackItem> items = random_blobs(300, 7);
  size_t texels = 0;
  for (const PackItem& it : items) texels += it.texels;
  std::vector<Placement> a, b;
  // Room for 1.35x the claimed texels (the packer reaches about 80% on such blobs).
  const int side = static_cast<int>(std::ceil(std::sqrt(texels * 1.35)));
  ASSERT_TRUE(pack_items(items, side, side, a)) << side;
  expect_disjoint(items, a, side, side);
  ASSERT_TRUE(pack_items(items, side, side, b));
  for (size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].rotation, b[i].rotation);
  }
}

TEST(Packer, FailsWhenTheItemsCannotFit) {
  const std::vector<PackItem> items = random_blobs(50, 3);
  size_t texels = 0;
  for (const PackItem& it : items) texels += it.texels;
  const int side = static_cast<int>(std::sqrt(texels * 0.9));
  std::vector<Placement> out;
  EXPECT_FALSE(pack_items(items, side, side, out));
}

}  // namespace
}  // namespace trillium::pipeline::parameterize
