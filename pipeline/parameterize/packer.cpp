#include "pipeline/parameterize/packer.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <numeric>

namespace trillium::pipeline::parameterize {
namespace {

// An item after a quarter turn, as rows of 64-bit words and as runs of claimed texels.
struct Variant {
  int w = 0, h = 0, words = 0;
  std::vector<uint64_t> rows;
  std::vector<int> run_offsets;           // CSR per row into runs
  std::vector<std::pair<int, int>> runs;  // (first column, length)
  std::vector<int> longest;               // per row: its longest run's length
  std::vector<int> row_order;             // rows by longest run, longest first
};

Variant make_variant(const PackItem& it, int r) {
  Variant v;
  v.w = r % 2 == 0 ? it.w : it.h;
  v.h = r % 2 == 0 ? it.h : it.w;
  v.words = (v.w + 63) / 64;
  v.rows.assign(static_cast<size_t>(v.h) * v.words, 0);
  for (int y = 0; y < it.h; ++y) {
    for (int x = 0; x < it.w; ++x) {
      if (!it.bits[static_cast<size_t>(y) * it.w + x]) continue;
      const TurnedTexel t = turned_texel(x, y, it.w, it.h, r);
      v.rows[static_cast<size_t>(t.y) * v.words + (t.x >> 6)] |= uint64_t{1} << (t.x & 63);
    }
  }
  v.run_offsets.assign(v.h + 1, 0);
  v.longest.assign(v.h, 0);
  for (int y = 0; y < v.h; ++y) {
    const uint64_t* row = &v.rows[static_cast<size_t>(y) * v.words];
    auto bit = [&](int x) { return (row[x >> 6] >> (x & 63)) & 1; };
    for (int x = 0; x < v.w;) {
      while (x < v.w && !bit(x)) ++x;
      const int start = x;
      while (x < v.w && bit(x)) ++x;
      if (x > start) {
        v.runs.push_back({start, x - start});
        v.longest[y] = std::max(v.longest[y], x - start);
      }
    }
    v.run_offsets[y + 1] = static_cast<int>(v.runs.size());
  }
  v.row_order.resize(v.h);
  std::iota(v.row_order.begin(), v.row_order.end(), 0);
  std::stable_sort(v.row_order.begin(), v.row_order.end(),
                   [&](int a, int b) { return v.longest[a] > v.longest[b]; });
  return v;
}

// Column intervals [lo, hi] (inclusive), sorted and disjoint.
using Intervals = std::vector<std::pair<int, int>>;

class Occupancy {
 public:
  Occupancy(int width, int height)
      : w_(width),
        words_((width + 63) / 64),
        bits_(static_cast<size_t>(height) * words_, 0),
        free_(height, Intervals{{0, width - 1}}),
        max_run_(height, width) {}

  int max_run(int y) const { return max_run_[y]; }

  // The lowest column x <= xmax at which v fits with its row 0 on row y, or -1. For a run
  // (a, len) of item row r, the columns that keep it on free texels are, for every free run
  // [s, e] of row y + r at least len long, [s - a, e - len + 1 - a]; the item fits where every
  // run's intervals meet.
  int first_fit(const Variant& v, int y, int xmax, Intervals& feasible, Intervals& scratch) const {
    feasible.assign(1, {0, xmax});
    for (int r : v.row_order) {
      const Intervals& row = free_[y + r];
      for (int i = v.run_offsets[r]; i < v.run_offsets[r + 1]; ++i) {
        const auto [a, len] = v.runs[i];
        scratch.clear();
        for (const auto& [lo, hi] : feasible) {
          // Free runs that end late enough for some x >= lo, in order, until they start too late.
          auto it = std::lower_bound(
              row.begin(), row.end(), lo + a + len - 1,
              [](const std::pair<int, int>& run, int end) { return run.second < end; });
          for (; it != row.end() && it->first - a <= hi; ++it) {
            if (it->second - it->first + 1 < len) continue;
            const int l = std::max(lo, it->first - a), h = std::min(hi, it->second - len + 1 - a);
            if (l <= h) scratch.push_back({l, h});
          }
        }
        feasible.swap(scratch);
        if (feasible.empty()) return -1;
      }
    }
    return feasible.front().first;
  }

  void place(const Variant& v, int x, int y) {
    const int shift = x & 63, base = x >> 6;
    for (int r = 0; r < v.h; ++r) {
      const uint64_t* item = &v.rows[static_cast<size_t>(r) * v.words];
      uint64_t* atlas = &bits_[static_cast<size_t>(y + r) * words_ + base];
      for (int k = 0; k < v.words; ++k) {
        atlas[k] |= item[k] << shift;
        if (shift && (item[k] >> (64 - shift))) atlas[k + 1] |= item[k] >> (64 - shift);
      }
      rebuild_row(y + r);
    }
  }

 private:
  // The first column >= x in row y whose bit is `value`, or the width.
  int next_with(int y, int x, bool value) const {
    if (x >= w_) return w_;
    const uint64_t* row = &bits_[static_cast<size_t>(y) * words_];
    const uint64_t flip = value ? 0 : ~uint64_t{0};
    int i = x >> 6;
    uint64_t word = (row[i] ^ flip) & (~uint64_t{0} << (x & 63));
    while (!word) {
      if (++i == words_) return w_;
      word = row[i] ^ flip;
    }
    return std::min(w_, i * 64 + std::countr_zero(word));
  }

  void rebuild_row(int y) {
    Intervals& runs = free_[y];
    runs.clear();
    int best = 0;
    for (int x = next_with(y, 0, false); x < w_;) {
      const int o = next_with(y, x, true);
      runs.push_back({x, o - 1});
      best = std::max(best, o - x);
      x = next_with(y, o, false);
    }
    max_run_[y] = best;
  }

  int w_, words_;
  std::vector<uint64_t> bits_;
  std::vector<Intervals> free_;  // per row: its free runs
  std::vector<int> max_run_;     // per row: its longest free run
};

}  // namespace

bool pack_items(const std::vector<PackItem>& items, int width, int height,
                std::vector<Placement>& out) {
  std::vector<uint32_t> order(items.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return items[a].texels != items[b].texels ? items[a].texels > items[b].texels : a < b;
  });
  out.assign(items.size(), Placement{});
  Occupancy occ(width, height);
  Intervals feasible, scratch;
  for (uint32_t i : order) {
    Placement best{INT_MAX, INT_MAX, 0};
    Variant best_variant;
    for (int r = 0; r < 4; ++r) {
      Variant v = make_variant(items[i], r);
      if (v.w > width || v.h > height) continue;
      bool found = false;
      for (int y = 0; y <= height - v.h && y <= best.y && !found; ++y) {
        bool room = true;
        for (int k = 0; k < v.h && room; ++k)
          room = occ.max_run(y + v.row_order[k]) >= v.longest[v.row_order[k]];
        if (!room) continue;
        const int xmax = y == best.y ? std::min(best.x - 1, width - v.w) : width - v.w;
        if (xmax < 0) continue;
        const int x = occ.first_fit(v, y, xmax, feasible, scratch);
        if (x >= 0) {
          best = {x, y, r};
          found = true;
        }
      }
      if (found) best_variant = std::move(v);
    }
    if (best.y == INT_MAX) return false;
    occ.place(best_variant, best.x, best.y);
    out[i] = best;
  }
  return true;
}

TurnedTexel turned_texel(int x, int y, int w, int h, int rotation) {
  switch (rotation) {
    case 0:
      return {x, y};
    case 1:
      return {h - 1 - y, x};
    case 2:
      return {w - 1 - x, h - 1 - y};
    default:
      return {y, w - 1 - x};
  }
}

}  // namespace trillium::pipeline::parameterize
