#include "pipeline/sweep/tables.h"

#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

namespace trillium::sweep {

double Row::number(const std::string& c) const {
  const auto it = cells.find(c);
  if (it == cells.end()) return NAN;
  if (const double* d = std::get_if<double>(&it->second)) return *d;
  return NAN;
}

std::string Row::text(const std::string& c) const {
  const auto it = cells.find(c);
  if (it == cells.end()) return "";
  if (const std::string* s = std::get_if<std::string>(&it->second)) return *s;
  return "";
}

bool Row::flag(const std::string& c) const {
  const auto it = cells.find(c);
  if (it == cells.end()) return false;
  if (const bool* b = std::get_if<bool>(&it->second)) return *b;
  return false;
}

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"name", "setting or baseline"},
      {"kind",
       "prt (this system), sh (SH PRT baseline), ibl (no shadows), mc (equal-time Monte Carlo)"},
      {"level", "basis level of the bake"},
      {"budget", "dense L / coeffs K (kept nodes per texel) / error E"},
      {"encoding", "coefficient quantisation"},
      {"atlas_res", "atlas texels per side"},
      {"subdiv", "subdivision levels (empty: the scene's)"},
      {"views", "view slices per side"},
      {"mode", "player lighting strategy"},
      {"ssaa", "player supersampling per side"},
      {"table_lookup", "rotation table lookup"},
      {"rotation_grid", "rotation table grid and dims"},
      {"lookup_size", "prefiltered map size (0: from the map)"},
      {"relmse",
       "relative MSE against the converged reference (the scored pixels: covered, or the meshes' "
       "interior with --score-on meshes; RGB)"},
      {"psnr_linear_db", "PSNR on linear values, dB"},
      {"psnr_srgb_db", "PSNR on the tone-mapped sRGB image, dB"},
      {"ssim", "SSIM of the display luminance"},
      {"mean_ratio", "mean radiance test / reference"},
      {"bake_s", "precomputation wall time, s (bake; SH: transfer)"},
      {"object_bytes", "object archive file, bytes (SH: float32 transfer per covered pixel)"},
      {"geometry_bytes", "object archive: geometry part, bytes"},
      {"visibility_bytes", "object archive: visibility parts, bytes"},
      {"lobes_bytes", "object archive: BRDF lobe parts, bytes"},
      {"other_bytes", "object archive: json and coverage, bytes"},
      {"light_bytes", "light archive file, bytes (SH: float32 RGB coefficients)"},
      {"total_bytes", "object + light, bytes"},
      {"gl_frame_ms", "median GPU frame time of trillium-player --headless, ms"},
      {"cpu_frame_ms",
       "median wall frame time on the CPU, ms (player --cpu; SH/IBL: dot products; mc: render)"},
      {"frame_ms",
       "the frame time plotted, ms (gl_frame_ms for prt rows, cpu_frame_ms for baselines)"},
      {"frame_clock", "gl or cpu: which of the two frame_ms is"},
      {"pareto_time", "on the front of relmse vs frame_ms"},
      {"pareto_size", "on the front of relmse vs total_bytes"},
      {"paper", "the paper's configuration (dense level 1, table lookup)"},
      {"note", "remarks"},
  };
  return c;
}

std::string cell_text(const Cell& c) {
  if (std::holds_alternative<std::monostate>(c)) return "";
  if (const bool* b = std::get_if<bool>(&c)) return *b ? "1" : "0";
  if (const std::string* s = std::get_if<std::string>(&c)) return *s;
  const double d = std::get<double>(c);
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  if (d == std::floor(d) && std::fabs(d) < 1e15) return fmt::format("{}", (long long)d);
  return fmt::format("{:.6g}", d);
}

namespace {

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string md_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string to_csv(const std::vector<Row>& rows) {
  std::string out;
  for (size_t i = 0; i < columns().size(); ++i) {
    if (i) out += ',';
    out += columns()[i].name;
  }
  out += "\n";
  for (const Row& r : rows) {
    for (size_t i = 0; i < columns().size(); ++i) {
      const auto it = r.cells.find(columns()[i].name);
      if (i) out += ',';
      out += csv_field(it == r.cells.end() ? "" : cell_text(it->second));
    }
    out += "\n";
  }
  return out;
}

std::string to_markdown(const std::vector<Row>& rows, const std::string& title,
                        const std::string& notes) {
  struct Md {
    const char* column;
    const char* header;
    double scale;  // numbers are divided by this (bytes -> KiB)
  };
  static const Md md[] = {
      {"name", "setting", 1},
      {"kind", "kind", 1},
      {"level", "L", 1},
      {"budget", "budget", 1},
      {"encoding", "enc.", 1},
      {"atlas_res", "atlas", 1},
      {"mode", "mode", 1},
      {"ssaa", "SSAA", 1},
      {"table_lookup", "lookup", 1},
      {"rotation_grid", "rot. grid", 1},
      {"relmse", "relMSE", 1},
      {"psnr_linear_db", "PSNR lin (dB)", 1},
      {"psnr_srgb_db", "PSNR sRGB (dB)", 1},
      {"ssim", "SSIM", 1},
      {"bake_s", "bake (s)", 1},
      {"object_bytes", "object (KiB)", 1024},
      {"light_bytes", "light (KiB)", 1024},
      {"gl_frame_ms", "GL (ms)", 1},
      {"cpu_frame_ms", "CPU (ms)", 1},
      {"pareto_time", "front t", 1},
      {"pareto_size", "front s", 1},
      {"note", "note", 1},
  };
  std::string out = "# ";
  out += title;
  out += "\n\n|";
  std::string rule = "|";
  for (const Md& m : md) {
    out += ' ';
    out += m.header;
    out += " |";
    rule += "---|";
  }
  out += '\n';
  out += rule;
  out += '\n';
  for (const Row& r : rows) {
    out += "|";
    for (const Md& m : md) {
      const auto it = r.cells.find(m.column);
      std::string t;
      if (it != r.cells.end()) {
        if (const double* d = std::get_if<double>(&it->second)) {
          t = m.scale != 1 ? fmt::format("{:.1f}", *d / m.scale) : cell_text(Cell(*d));
        } else if (const bool* b = std::get_if<bool>(&it->second)) {
          t = *b ? "**yes**" : "";
        } else {
          t = cell_text(it->second);
        }
      }
      if (r.flag("paper") && std::string(m.column) == "name") t = fmt::format("**{}** (paper)", t);
      out += ' ';
      out += md_escape(t);
      out += " |";
    }
    out += "\n";
  }
  out += '\n';
  out += notes;
  return out;
}

nlohmann::json to_json(const std::vector<Row>& rows) {
  nlohmann::json a = nlohmann::json::array();
  for (const Row& r : rows) {
    nlohmann::json o = nlohmann::json::object();
    for (const Column& c : columns()) {
      const auto it = r.cells.find(c.name);
      if (it == r.cells.end() || std::holds_alternative<std::monostate>(it->second)) {
        o[c.name] = nullptr;
      } else if (const double* d = std::get_if<double>(&it->second)) {
        o[c.name] = std::isfinite(*d) ? nlohmann::json(*d) : nlohmann::json(nullptr);
      } else if (const bool* b = std::get_if<bool>(&it->second)) {
        o[c.name] = *b;
      } else {
        o[c.name] = std::get<std::string>(it->second);
      }
    }
    a.push_back(o);
  }
  return a;
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
      any = true;
    } else if (c == '\n') {
      row.push_back(field);
      rows.push_back(row);
      row.clear();
      field.clear();
      any = false;
    } else if (c != '\r') {
      field += c;
      any = true;
    }
  }
  if (quoted) throw std::invalid_argument("CSV: unterminated quoted field");
  if (any) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace trillium::sweep
