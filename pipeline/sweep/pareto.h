// The Pareto front of a two-objective minimisation (error and frame time, or error and size).
#pragma once

#include <vector>

namespace trillium::sweep {

struct Point2 {
  double x = 0.0, y = 0.0;
  bool valid = true;  // false: not a candidate (a missing or non-finite measurement)
};

// on_front[i]: point i is valid and no valid point j is <= in both coordinates and < in one.
// Equal points are all on the front. O(n^2), n is a sweep's row count.
std::vector<bool> pareto_front(const std::vector<Point2>& points);

}  // namespace trillium::sweep
