#include "pipeline/sweep/grid.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/core.h>

#include "pipeline/bake/bake_settings.h"

namespace trillium::sweep {
namespace {

using nlohmann::json;

std::string fmt_double(double v) {
  return fmt::format("{}", v);
}

[[noreturn]] void fail(const std::string& source, const std::string& pointer,
                       const std::string& what) {
  throw std::invalid_argument(
      fmt::format("{}: {}: {}", source, pointer.empty() ? "/" : pointer, what));
}

struct Reader {
  const std::string& source;

  int integer(const json& v, const std::string& ptr, int lo, int hi) const {
    if (!v.is_number_integer()) fail(source, ptr, "expected an integer");
    const long long x = v.get<long long>();
    if (x < lo || x > hi) fail(source, ptr, fmt::format("{} outside {}..{}", x, lo, hi));
    return int(x);
  }
  double number(const json& v, const std::string& ptr, double lo, double hi) const {
    if (!v.is_number()) fail(source, ptr, "expected a number");
    const double x = v.get<double>();
    if (!(x >= lo && x <= hi)) fail(source, ptr, fmt::format("{} outside [{}, {}]", x, lo, hi));
    return x;
  }
  std::string choice(const json& v, const std::string& ptr,
                     const std::vector<std::string>& allowed) const {
    if (!v.is_string()) fail(source, ptr, "expected a string");
    const std::string s = v.get<std::string>();
    for (const std::string& a : allowed)
      if (s == a) return s;
    std::string list;
    for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
    fail(source, ptr, fmt::format("'{}' is not one of {}", s, list));
  }
  std::string string(const json& v, const std::string& ptr) const {
    if (!v.is_string()) fail(source, ptr, "expected a string");
    return v.get<std::string>();
  }
  bool boolean(const json& v, const std::string& ptr) const {
    if (!v.is_boolean()) fail(source, ptr, "expected true or false");
    return v.get<bool>();
  }
};

// Applies the keys of one object (a setting or the defaults) onto s.
void apply(const json& obj, const std::string& ptr, const Reader& r, Setting& s) {
  if (!obj.is_object()) fail(r.source, ptr, "expected an object");
  int budgets = 0;
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const std::string& k = it.key();
    const json& v = it.value();
    const std::string p = ptr + "/" + k;
    if (k == "name") {
      s.name = r.string(v, p);
      if (s.name.empty() || s.name.find_first_of("/\\,\n\"") != std::string::npos)
        fail(r.source, p, "a name must be non-empty without / \\ , \" or newlines");
    } else if (k == "level") {
      s.bake.level = r.integer(v, p, 0, 7);
    } else if (k == "dense") {
      s.bake.budget = "dense";
      s.bake.dense = r.integer(v, p, 0, 7);
      ++budgets;
    } else if (k == "coeffs") {
      s.bake.budget = "coeffs";
      s.bake.coeffs = r.integer(v, p, 1, 1 << 20);
      ++budgets;
    } else if (k == "error") {
      s.bake.budget = "error";
      s.bake.error = r.number(v, p, 0.0, 1.0);
      ++budgets;
    } else if (k == "encoding") {
      s.bake.encoding = r.choice(v, p, {"snorm16", "snorm8", "float16", "float32"});
    } else if (k == "atlas_res") {
      s.bake.atlas_res = r.integer(v, p, 8, 16384);
    } else if (k == "subdiv") {
      s.bake.subdiv = r.integer(v, p, 0, 8);
    } else if (k == "views") {
      s.bake.views = r.integer(v, p, 2, int(pipeline::kMaxViewsPerSide));
    } else if (k == "rays_per_side") {
      s.bake.rays_per_side = r.integer(v, p, 1, 16);
    } else if (k == "mode") {
      s.render.mode = r.choice(v, p, {"paper", "wavelet-lookup", "wavelet-table"});
    } else if (k == "table_lookup") {
      s.render.table_lookup = r.choice(v, p, {"nearest", "interpolate"});
    } else if (k == "ssaa") {
      s.render.ssaa = r.integer(v, p, 1, 8);
    } else if (k == "paper_level") {
      s.render.paper_level = r.integer(v, p, 1, 2);
    } else if (k == "grid") {
      s.light.grid = r.choice(v, p, {"hopf", "euler"});
    } else if (k == "grid_dims") {
      s.light.grid_dims = r.string(v, p);
      if (s.light.grid_dims.find_first_not_of("0123456789,") != std::string::npos)
        fail(r.source, p, "expected comma-separated integers, e.g. \"2,42\"");
    } else if (k == "lookup_size") {
      s.light.lookup_size = r.integer(v, p, 0, 8192);
      if (s.light.lookup_size & (s.light.lookup_size - 1))
        fail(r.source, p, "expected 0 or a power of two");
    } else if (k == "paper") {
      s.paper = r.boolean(v, p);
    } else if (k == "default") {
      s.is_default = r.boolean(v, p);
    } else {
      fail(r.source, p, "unknown key");
    }
  }
  if (budgets > 1) fail(r.source, ptr, "at most one of dense, coeffs and error");
}

void check(const Setting& s, const std::string& ptr, const std::string& source) {
  if (s.bake.budget == "dense" && s.bake.dense > s.bake.level)
    fail(source, ptr + "/dense",
         fmt::format("dense {} above level {}", s.bake.dense, s.bake.level));
  if (s.render.mode == "paper" && s.render.paper_level > s.bake.level)
    fail(source, ptr + "/paper_level",
         fmt::format("paper_level {} above level {}", s.render.paper_level, s.bake.level));
  if (s.render.mode == "wavelet-table" && s.bake.level > 5)
    fail(source, ptr + "/level", "wavelet-table needs a rotation table at the level (at most 5)");
}

}  // namespace

std::string BakeSettings::budget_label() const {
  if (budget == "dense") return fmt::format("dense {}", dense);
  if (budget == "error") return "error " + fmt_double(error);
  return fmt::format("coeffs {}", coeffs);
}

std::vector<std::string> BakeSettings::args() const {
  std::vector<std::string> a = {"--level", std::to_string(level)};
  if (budget == "dense") {
    a.insert(a.end(), {"--dense", std::to_string(dense)});
  } else if (budget == "error") {
    a.insert(a.end(), {"--error", fmt_double(error)});
  } else {
    a.insert(a.end(), {"--coeffs", std::to_string(coeffs)});
  }
  a.insert(a.end(), {"--encoding", encoding, "--atlas-res", std::to_string(atlas_res), "--views",
                     std::to_string(views), "--rays-per-side", std::to_string(rays_per_side)});
  if (subdiv) a.insert(a.end(), {"--subdiv", std::to_string(*subdiv)});
  return a;
}

std::vector<std::string> LightSettings::args() const {
  // --clamp: maps from the wild hold tiny negative values (forest.exr: -4e-6); the tool repairs
  // them with a warning (in the setting's log) instead of failing the sweep.
  std::vector<std::string> a = {"--strategy", strategy, "--clamp"};
  if (strategy == "table") {
    a.insert(a.end(), {"--table-level", std::to_string(level), "--grid", grid});
    if (!grid_dims.empty()) a.insert(a.end(), {"--grid-dims", grid_dims});
  } else {
    a.insert(a.end(),
             {"--level", std::to_string(level), "--lookup-size", std::to_string(lookup_size)});
  }
  return a;
}

std::vector<std::string> RenderSettings::args() const {
  std::vector<std::string> a = {"--mode", mode};
  if (mode != "wavelet-lookup") a.insert(a.end(), {"--table-lookup", table_lookup});
  if (mode == "paper") a.insert(a.end(), {"--paper-level", std::to_string(paper_level)});
  if (ssaa > 1) a.insert(a.end(), {"--ssaa", std::to_string(ssaa)});
  return a;
}

void Setting::derive_light() {
  if (render.mode == "wavelet-lookup") {
    light.strategy = "lookup";
    light.level = bake.level;
  } else {
    light.strategy = "table";
    light.level = render.mode == "paper" ? render.paper_level : bake.level;
  }
}

Grid parse_grid(const json& j, const std::string& source) {
  const Reader r{source};
  if (!j.is_object()) fail(source, "", "expected an object with \"settings\"");
  Setting base;
  Grid g;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (it.key() != "defaults" && it.key() != "settings" && it.key() != "baselines")
      fail(source, "/" + it.key(), "unknown key (expected defaults, settings, baselines)");
  }
  if (j.contains("defaults")) {
    if (j["defaults"].contains("name")) fail(source, "/defaults/name", "a default cannot name");
    apply(j["defaults"], "/defaults", r, base);
  }
  if (!j.contains("settings")) fail(source, "", "missing \"settings\"");
  const json& list = j["settings"];
  if (!list.is_array() || list.empty()) fail(source, "/settings", "expected a non-empty array");
  std::set<std::string> names;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string ptr = "/settings/" + std::to_string(i);
    Setting s = base;
    s.name = "setting-" + std::to_string(i);
    apply(list[i], ptr, r, s);
    check(s, ptr, source);
    s.derive_light();
    if (!names.insert(s.name).second) fail(source, ptr + "/name", "'" + s.name + "' used twice");
    g.settings.push_back(s);
  }
  if (j.contains("baselines")) {
    const json& b = j["baselines"];
    if (!b.is_object()) fail(source, "/baselines", "expected an object");
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string p = "/baselines/" + it.key();
      if (it.key() == "sh_orders") {
        if (!it.value().is_array()) fail(source, p, "expected an array of orders (1..8)");
        g.baselines.sh_orders.clear();
        for (size_t i = 0; i < it.value().size(); ++i)
          g.baselines.sh_orders.push_back(
              r.integer(it.value()[i], p + "/" + std::to_string(i), 1, 8));
      } else if (it.key() == "sh_rays_per_side") {
        g.baselines.sh_rays_per_side = r.integer(it.value(), p, 1, 64);
      } else if (it.key() == "ibl") {
        g.baselines.ibl = r.boolean(it.value(), p);
      } else if (it.key() == "equal_time") {
        g.baselines.equal_time = r.boolean(it.value(), p);
      } else {
        fail(source, p, "unknown key (expected sh_orders, sh_rays_per_side, ibl, equal_time)");
      }
    }
  }
  return g;
}

Grid load_grid(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open the grid file");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(fmt::format("{}: not JSON: {}", file.string(), e.what()));
  }
  return parse_grid(j, file.string());
}

Grid default_grid() {
  // Levels and atlas sizes are kept where a 2-core machine bakes the whole grid in minutes;
  // each axis varies from one of two anchors (paper-d1 and lookup-l4-c128).
  const json j = R"({
    "defaults": {"atlas_res": 128},
    "settings": [
      {"name": "paper-d1", "level": 1, "dense": 1, "mode": "paper", "paper": true},
      {"name": "paper-d1-nearest", "level": 1, "dense": 1, "mode": "paper",
       "table_lookup": "nearest"},
      {"name": "paper-d1-euler", "level": 1, "dense": 1, "mode": "paper", "grid": "euler"},
      {"name": "paper-d1-hopf1x12", "level": 1, "dense": 1, "mode": "paper", "grid_dims": "1,12"},
      {"name": "paper-d2-hopf1x12", "level": 2, "dense": 2, "mode": "paper", "paper_level": 2,
       "grid_dims": "1,12"},
      {"name": "table-l2-c64-hopf1x12", "level": 2, "coeffs": 64, "mode": "wavelet-table",
       "grid_dims": "1,12"},
      {"name": "lookup-l2-c64", "level": 2, "coeffs": 64},
      {"name": "lookup-l2-c128", "level": 2, "coeffs": 128},
      {"name": "lookup-l3-c32", "level": 3, "coeffs": 32},
      {"name": "lookup-l3-c128", "level": 3, "coeffs": 128},
      {"name": "lookup-l3-c128-atlas64", "level": 3, "coeffs": 128, "atlas_res": 64},
      {"name": "lookup-l3-c128-atlas256", "level": 3, "coeffs": 128, "atlas_res": 256},
      {"name": "lookup-l3-c128-subdiv1", "level": 3, "coeffs": 128, "subdiv": 1},
      {"name": "lookup-l4-c128", "level": 4, "coeffs": 128, "default": true},
      {"name": "lookup-l5-c128", "level": 5, "coeffs": 128},
      {"name": "lookup-l4-e0.05", "level": 4, "error": 0.05},
      {"name": "lookup-l4-c128-snorm8", "level": 4, "coeffs": 128, "encoding": "snorm8"},
      {"name": "lookup-l4-c128-float16", "level": 4, "coeffs": 128, "encoding": "float16"}
    ],
    "baselines": {"sh_orders": [3, 4, 5, 6, 7, 8], "sh_rays_per_side": 16, "ibl": true,
                  "equal_time": true}
  })"_json;
  return parse_grid(j, "the built-in default grid");
}

Grid quick_grid() {
  // Small: level <= 2, a 64-texel atlas, 2 view slices per side (the glossy slices dominate a
  // bake's time otherwise), a 1 x 12 Hopf table; six settings, five bakes (two lookup levels
  // for the convergence plot).
  const json j = R"({
    "defaults": {"atlas_res": 64, "views": 2, "grid_dims": "1,12"},
    "settings": [
      {"name": "paper-d1", "level": 1, "dense": 1, "mode": "paper", "paper": true},
      {"name": "table-d1", "level": 1, "dense": 1, "mode": "wavelet-table",
       "table_lookup": "nearest"},
      {"name": "lookup-l1-c32", "level": 1, "coeffs": 32},
      {"name": "lookup-l2-c32", "level": 2, "coeffs": 32, "default": true},
      {"name": "lookup-l2-e0.1", "level": 2, "error": 0.1},
      {"name": "lookup-l2-c32-snorm8", "level": 2, "coeffs": 32, "encoding": "snorm8"}
    ],
    "baselines": {"sh_orders": [3, 8], "sh_rays_per_side": 8, "ibl": true, "equal_time": true}
  })"_json;
  return parse_grid(j, "the built-in quick grid");
}

}  // namespace trillium::sweep
