#include "pipeline/sweep/pareto.h"

#include <cmath>

namespace trillium::sweep {

std::vector<bool> pareto_front(const std::vector<Point2>& p) {
  std::vector<bool> front(p.size(), false);
  auto ok = [](const Point2& q) { return q.valid && std::isfinite(q.x) && std::isfinite(q.y); };
  for (size_t i = 0; i < p.size(); ++i) {
    if (!ok(p[i])) continue;
    bool dominated = false;
    for (size_t j = 0; j < p.size() && !dominated; ++j) {
      if (j == i || !ok(p[j])) continue;
      dominated = p[j].x <= p[i].x && p[j].y <= p[i].y && (p[j].x < p[i].x || p[j].y < p[i].y);
    }
    front[i] = !dominated;
  }
  return front;
}

}  // namespace trillium::sweep
