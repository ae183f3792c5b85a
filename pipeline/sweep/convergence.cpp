#include "pipeline/sweep/convergence.h"

#include <cmath>
#include <set>
#include <string>

namespace trillium::sweep {

namespace {

// The columns that, with the level left out, name a series: a setting's mode and budget first
// (every label starts with them), then encoding, atlas, subdivision, views, lighting strategy and
// supersampling.
const std::vector<const char*>& series_columns() {
  static const std::vector<const char*> c = {
      "mode",  "budget",       "encoding",      "atlas_res",   "subdiv",
      "views", "table_lookup", "rotation_grid", "lookup_size", "ssaa"};
  return c;
}

struct Group {
  std::vector<std::string> key;                   // cell_text of series_columns(), in order
  std::vector<std::pair<double, double>> points;  // (level, relmse)
  size_t distinct_levels() const {
    std::set<double> levels;
    for (const auto& p : points) levels.insert(p.first);
    return levels.size();
  }
};

std::string label(const Group& g, const std::vector<bool>& differs) {
  std::string s = g.key[0] + ", " + g.key[1];  // mode, budget
  const std::vector<const char*>& c = series_columns();
  for (size_t i = 2; i < c.size(); ++i)
    if (differs[i]) s += ", " + std::string(c[i]) + " " + (g.key[i].empty() ? "-" : g.key[i]);
  return s;
}

}  // namespace

std::vector<PlotSeries> level_series(const std::vector<Row>& rows) {
  std::vector<Group> groups;
  for (const Row& r : rows) {
    const double level = r.number("level"), error = r.number("relmse");
    if (r.text("kind") != "prt" || !std::isfinite(level) || !std::isfinite(error)) continue;
    std::vector<std::string> key;
    for (const char* c : series_columns()) {
      const auto it = r.cells.find(c);
      key.push_back(it == r.cells.end() ? "" : cell_text(it->second));
    }
    Group* g = nullptr;
    for (Group& h : groups)
      if (h.key == key) g = &h;
    if (!g) g = &groups.emplace_back(Group{key, {}});
    g->points.emplace_back(level, error);
  }
  std::erase_if(groups, [](const Group& g) { return g.distinct_levels() < 2; });
  std::vector<bool> differs(series_columns().size(), false);
  for (const Group& g : groups)
    for (size_t i = 0; i < differs.size(); ++i)
      if (g.key[i] != groups.front().key[i]) differs[i] = true;
  std::vector<PlotSeries> out;
  for (const Group& g : groups) out.push_back({label(g, differs), g.points});
  return out;
}

}  // namespace trillium::sweep
