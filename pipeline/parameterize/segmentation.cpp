#include "pipeline/parameterize/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <memory>
#include <queue>
#include <unordered_map>

#include <glm/geometric.hpp>

#include "format/conventions/local_frame.h"
#include "pipeline/parameterize/geometry2d.h"

namespace trillium::pipeline::parameterize {
namespace {

const glm::dvec3 kAxes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

// Faces by the grid cells their projected bounding boxes touch. A face may be listed in several
// cells; callers deduplicate.
class FaceGrid {
 public:
  explicit FaceGrid(double cell) : inv_cell_(1.0 / cell) {}

  void insert(uint32_t face, const Box2& b) {
    const auto [x0, y0, x1, y1] = range(b);
    for (int64_t y = y0; y <= y1; ++y)
      for (int64_t x = x0; x <= x1; ++x) cells_[key(x, y)].push_back(face);
  }
  // Calls fn(face) for the faces of every cell b touches until fn returns false; returns false
  // then, true otherwise.
  template <class Fn>
  bool query(const Box2& b, Fn&& fn) const {
    const auto [x0, y0, x1, y1] = range(b);
    for (int64_t y = y0; y <= y1; ++y) {
      for (int64_t x = x0; x <= x1; ++x) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (uint32_t f : it->second)
          if (!fn(f)) return false;
      }
    }
    return true;
  }

 private:
  std::array<int64_t, 4> range(const Box2& b) const {
    return {static_cast<int64_t>(std::floor(b.lo.x * inv_cell_)),
            static_cast<int64_t>(std::floor(b.lo.y * inv_cell_)),
            static_cast<int64_t>(std::floor(b.hi.x * inv_cell_)),
            static_cast<int64_t>(std::floor(b.hi.y * inv_cell_))};
  }
  static uint64_t key(int64_t x, int64_t y) {
    return (static_cast<uint64_t>(x) << 32) ^ (static_cast<uint64_t>(y) & 0xffffffffull);
  }
  double inv_cell_;
  std::unordered_map<uint64_t, std::vector<uint32_t>> cells_;
};

struct ChartState {
  glm::dvec3 axis, u, v;
  std::vector<uint32_t> faces;
  double area = 0.0, projected_area = 0.0;
  std::unique_ptr<FaceGrid> grid;
  bool alive = true;
};

// Faces tentatively added to a chart during a merge, kept apart until the merge commits.
struct Overlay {
  std::unique_ptr<FaceGrid> grid;
};

class Segmenter {
 public:
  Segmenter(const MeshGraph& g, const SegmentationParams& p) : g_(g), p_(p) {
    const size_t nf = g.face_count();
    chart_.assign(nf, kNone);
    proj_.resize(nf);
    overlay_proj_.resize(nf);
    box_.resize(nf);
    overlay_box_.resize(nf);
    mark_.assign(nf, 0);
    close_mark_.assign(nf, 0);
    reached_mark_.assign(nf, 0);
    overlay_mark_.assign(nf, 0);
    dist_.assign(nf, 0.0);
    dist_mark_.assign(nf, 0);
    target_mark_.assign(nf, 0);
    double edge_sum = 0.0;
    for (size_t f = 0; f < nf; ++f) {
      for (int k = 0; k < 3; ++k)
        edge_sum +=
            glm::distance(g.position[g.corners[f][k]], g.position[g.corners[f][(k + 1) % 3]]);
    }
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& c : g.corners)
      for (uint32_t v : c) lo = glm::min(lo, g.position[v]), hi = glm::max(hi, g.position[v]);
    extent_ = glm::length(hi - lo);
    eps_ = 1e-9 * extent_;
    cell_ = std::max(p.contact_margin, edge_sum / (3.0 * nf));
    if (!(cell_ > 0.0)) cell_ = extent_ > 0.0 ? extent_ : 1.0;
  }

  Segmentation run() {
    const std::vector<int> label = smoothed_labels();
    grow(label);
    Segmentation out;
    out.grown_charts = static_cast<uint32_t>(charts_.size());
    if (p_.merge_area > 0.0) merge();
    // Renumber the surviving charts by their lowest face.
    std::vector<uint32_t> renumber(charts_.size(), kNone);
    out.face_chart.resize(g_.face_count());
    for (size_t f = 0; f < g_.face_count(); ++f) {
      uint32_t& r = renumber[chart_[f]];
      if (r == kNone) {
        r = static_cast<uint32_t>(out.axis.size());
        out.axis.push_back(charts_[chart_[f]].axis);
        out.u.push_back(charts_[chart_[f]].u);
        out.v.push_back(charts_[chart_[f]].v);
      }
      out.face_chart[f] = r;
    }
    return out;
  }

 private:
  std::vector<int> smoothed_labels() const {
    const size_t nf = g_.face_count();
    std::vector<int> label(nf);
    for (size_t f = 0; f < nf; ++f) {
      int best = 0;
      for (int a = 1; a < 6; ++a)
        if (glm::dot(g_.normal[f], kAxes[a]) > glm::dot(g_.normal[f], kAxes[best])) best = a;
      label[f] = best;
    }
    for (int iteration = 0; iteration < 3; ++iteration) {
      std::vector<int> next = label;
      for (size_t f = 0; f < nf; ++f) {
        const auto& nb = g_.neighbour[f];
        for (int k = 0; k < 3; ++k) {
          if (nb[k] == kNone) continue;
          const int l = label[nb[k]];
          if (l == label[f]) continue;
          int votes = 0;
          for (int j = 0; j < 3; ++j) votes += nb[j] != kNone && label[nb[j]] == l;
          if (votes >= 2 && glm::dot(g_.normal[f], kAxes[l]) >= p_.cos_min) {
            next[f] = l;
            break;
          }
        }
      }
      label.swap(next);
    }
    return label;
  }

  uint32_t new_chart(const glm::dvec3& axis) {
    ChartState c;
    c.axis = axis;
    c.u = conventions::any_perpendicular(axis);
    c.v = glm::cross(axis, c.u);
    c.grid = std::make_unique<FaceGrid>(cell_);
    charts_.push_back(std::move(c));
    return static_cast<uint32_t>(charts_.size() - 1);
  }

  Tri2 project(uint32_t f, const ChartState& c) const {
    Tri2 t;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3& p = g_.position[g_.corners[f][k]];
      t[k] = {glm::dot(p, c.u), glm::dot(p, c.v)};
    }
    return t;
  }

  void add(uint32_t f, uint32_t c, const Tri2& t) {
    ChartState& s = charts_[c];
    chart_[f] = c;
    proj_[f] = t;
    box_[f] = bounds(t);
    s.grid->insert(f, box_[f]);
    s.faces.push_back(f);
    s.area += g_.area[f];
    s.projected_area += g_.area[f] * glm::dot(g_.normal[f], s.axis);
  }

  // The chart test of segmentation.h for face f (projected as tf) joining chart c, with the
  // faces of `overlay` counted as part of c.
  bool can_add(uint32_t f, uint32_t c, const Tri2& tf, const Overlay* overlay) {
    const double m = p_.contact_margin;
    const Box2 bf = bounds(tf);
    Box2 q = bf;
    q.lo -= glm::dvec2(m);
    q.hi += glm::dvec2(m);
    ++stamp_;
    close_.clear();
    // Overlap needs the faces whose boxes meet f's; the contact test starts from every face whose
    // box comes within m of f's (a superset of those within distance m).
    auto visit = [&](uint32_t h) {
      if (mark_[h] == stamp_ || h == f) return true;
      mark_[h] = stamp_;
      const bool tentative = overlay_mark_[h] == overlay_stamp_;
      const Box2& bh = tentative ? overlay_box_[h] : box_[h];
      if (bh.lo.x > q.hi.x || bh.hi.x < q.lo.x || bh.lo.y > q.hi.y || bh.hi.y < q.lo.y) return true;
      if (bh.lo.x < bf.hi.x && bh.hi.x > bf.lo.x && bh.lo.y < bf.hi.y && bh.hi.y > bf.lo.y &&
          interiors_overlap(tf, tentative ? overlay_proj_[h] : proj_[h], eps_))
        return false;
      if (m > 0.0) close_.push_back(h);
      return true;
    };
    if (!charts_[c].grid->query(q, visit)) return false;
    if (overlay && !overlay->grid->query(q, visit)) return false;
    if (close_.empty()) return true;
    return close_faces_related(f, tf);
  }

  // Every face of close_ that lies within the margin of f (projected as tf) is reached from f's
  // vertex neighbours through close_, or over the mesh within related_radius.
  bool close_faces_related(uint32_t f, const Tri2& tf) {
    ++stamp_;
    for (uint32_t h : close_) close_mark_[h] = stamp_;
    std::vector<uint32_t>& queue = bfs_;
    queue.clear();
    auto reach = [&](uint32_t h) {
      if (h != kNone && close_mark_[h] == stamp_ && reached_mark_[h] != stamp_) {
        reached_mark_[h] = stamp_;
        queue.push_back(h);
      }
    };
    // Reachability through faces sharing a vertex, from the faces around f's corners. Across
    // edges first (a sixth of the lookups), which usually reaches everything; only when it does
    // not are the reached faces' vertex neighbours added, which ends with the same set.
    for (uint32_t v : g_.corners[f])
      for (uint32_t h : g_.vertex_faces(v)) reach(h);
    for (size_t i = 0; i < queue.size(); ++i)
      for (uint32_t h : g_.neighbour[queue[i]]) reach(h);
    if (queue.size() == close_.size()) return true;
    for (size_t i = 0; i < queue.size(); ++i)
      for (uint32_t v : g_.corners[queue[i]])
        for (uint32_t h : g_.vertex_faces(v)) reach(h);
    if (queue.size() == close_.size()) return true;
    size_t targets = 0;
    for (uint32_t h : close_) {
      if (reached_mark_[h] == stamp_) continue;
      const Tri2& th = overlay_mark_[h] == overlay_stamp_ ? overlay_proj_[h] : proj_[h];
      if (triangle_distance(tf, th) >= p_.contact_margin) continue;
      target_mark_[h] = stamp_;
      ++targets;
    }
    return targets == 0 || geodesic_reaches(f, targets);
  }

  // Dijkstra from f over face centroids (faces sharing a vertex are neighbours), up to
  // related_radius; true when every face with target_mark_ == stamp_ is reached.
  bool geodesic_reaches(uint32_t f, size_t targets) {
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    dist_[f] = 0.0;
    dist_mark_[f] = stamp_;
    heap.push({0.0, f});
    while (!heap.empty()) {
      const auto [d, h] = heap.top();
      heap.pop();
      if (d > dist_[h]) continue;
      if (d > p_.related_radius) return false;
      if (target_mark_[h] == stamp_) {
        target_mark_[h] = 0;
        if (--targets == 0) return true;
      }
      for (uint32_t v : g_.corners[h]) {
        for (uint32_t k : g_.vertex_faces(v)) {
          const double nd = d + glm::distance(g_.centroid[h], g_.centroid[k]);
          if (dist_mark_[k] != stamp_ || nd < dist_[k]) {
            dist_mark_[k] = stamp_;
            dist_[k] = nd;
            heap.push({nd, k});
          }
        }
      }
    }
    return false;
  }

  void grow(const std::vector<int>& label) {
    const size_t nf = g_.face_count();
    std::vector<uint32_t> order(nf);
    std::vector<double> alignment(nf);
    for (size_t f = 0; f < nf; ++f) {
      order[f] = static_cast<uint32_t>(f);
      alignment[f] = glm::dot(g_.normal[f], kAxes[label[f]]);
    }
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      return alignment[a] != alignment[b] ? alignment[a] > alignment[b] : a < b;
    });
    std::deque<uint32_t> queue;
    for (uint32_t seed : order) {
      if (chart_[seed] != kNone) continue;
      const int l = label[seed];
      const uint32_t c = new_chart(kAxes[l]);
      add(seed, c, project(seed, charts_[c]));
      queue.assign(1, seed);
      while (!queue.empty()) {
        const uint32_t f = queue.front();
        queue.pop_front();
        for (uint32_t h : g_.neighbour[f]) {
          if (h == kNone || chart_[h] != kNone || label[h] != l) continue;
          const Tri2 t = project(h, charts_[c]);
          if (can_add(h, c, t, nullptr)) {
            add(h, c, t);
            queue.push_back(h);
          }
        }
      }
    }
  }

  // Moves chart c into chart t if every face passes; false (and nothing changed) otherwise.
  bool try_merge(uint32_t c, uint32_t t) {
    const ChartState& target = charts_[t];
    for (uint32_t f : charts_[c].faces)
      if (glm::dot(g_.normal[f], target.axis) < p_.cos_min) return false;
    // Breadth-first from the faces that touch t, so each face joins next to faces already in.
    std::vector<uint32_t> order;
    ++stamp_;
    const uint32_t seen = stamp_;
    for (uint32_t f : charts_[c].faces) {
      for (uint32_t h : g_.neighbour[f]) {
        if (h != kNone && chart_[h] == t && mark_[f] != seen) {
          mark_[f] = seen;
          order.push_back(f);
        }
      }
    }
    std::sort(order.begin(), order.end());
    for (size_t i = 0; i < order.size(); ++i) {
      for (uint32_t h : g_.neighbour[order[i]]) {
        if (h != kNone && chart_[h] == c && mark_[h] != seen) {
          mark_[h] = seen;
          order.push_back(h);
        }
      }
    }
    if (order.size() != charts_[c].faces.size()) return false;  // c not connected (cannot happen)

    Overlay overlay;
    overlay.grid = std::make_unique<FaceGrid>(cell_);
    ++overlay_stamp_;
    for (uint32_t f : order) {
      const Tri2 tf = project(f, target);
      if (!can_add(f, t, tf, &overlay)) {
        ++overlay_stamp_;  // forget the tentative faces
        return false;
      }
      overlay_mark_[f] = overlay_stamp_;
      overlay_proj_[f] = tf;
      overlay_box_[f] = bounds(tf);
      overlay.grid->insert(f, overlay_box_[f]);
    }
    ++overlay_stamp_;
    ChartState& from = charts_[c];
    from.faces.clear();
    from.alive = false;
    for (uint32_t f : order) add(f, t, overlay_proj_[f]);
    return true;
  }

  void merge() {
    // Shared boundary length between charts.
    std::vector<std::map<uint32_t, double>> shared(charts_.size());
    for (size_t f = 0; f < g_.face_count(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const uint32_t h = g_.neighbour[f][k];
        if (h == kNone || h < f || chart_[h] == chart_[f]) continue;
        const double len =
            glm::distance(g_.position[g_.corners[f][k]], g_.position[g_.corners[f][(k + 1) % 3]]);
        shared[chart_[f]][chart_[h]] += len;
        shared[chart_[h]][chart_[f]] += len;
      }
    }
    for (int round = 0; round < 4; ++round) {
      std::vector<uint32_t> order;
      for (uint32_t c = 0; c < charts_.size(); ++c)
        if (charts_[c].alive && charts_[c].projected_area < p_.merge_area) order.push_back(c);
      std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
        const double aa = charts_[a].projected_area, ab = charts_[b].projected_area;
        return aa != ab ? aa < ab : a < b;
      });
      bool merged_any = false;
      for (uint32_t c : order) {
        if (!charts_[c].alive || charts_[c].projected_area >= p_.merge_area) continue;
        std::vector<std::pair<double, uint32_t>> targets;
        for (const auto& [n, len] : shared[c])
          if (charts_[n].alive) targets.push_back({-len, n});
        std::sort(targets.begin(), targets.end());
        for (const auto& [neg_len, t] : targets) {
          if (!try_merge(c, t)) continue;
          for (const auto& [n, len] : shared[c]) {
            if (n == t) continue;
            shared[t][n] += len;
            shared[n][t] += len;
            shared[n].erase(c);
          }
          shared[t].erase(c);
          shared[c].clear();
          merged_any = true;
          break;
        }
      }
      if (!merged_any) break;
    }
  }

  const MeshGraph& g_;
  SegmentationParams p_;
  double extent_ = 1.0, eps_ = 0.0, cell_ = 1.0;
  std::vector<uint32_t> chart_;
  std::vector<Tri2> proj_, overlay_proj_;
  std::vector<Box2> box_, overlay_box_;
  std::vector<ChartState> charts_;
  std::vector<uint32_t> mark_, close_mark_, reached_mark_, overlay_mark_, dist_mark_, target_mark_;
  std::vector<double> dist_;
  std::vector<uint32_t> close_, bfs_;
  uint32_t stamp_ = 0, overlay_stamp_ = 1;
};

}  // namespace

Segmentation segment(const MeshGraph& graph, const SegmentationParams& params) {
  return Segmenter(graph, params).run();
}

}  // namespace trillium::pipeline::parameterize
