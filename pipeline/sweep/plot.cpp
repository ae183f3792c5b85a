#include "pipeline/sweep/plot.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string_view>

#include <fmt/core.h>

#include "format/io/atomic_file.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace trillium::sweep {
namespace {

struct Rgb {
  float r, g, b;
};
constexpr Rgb kBlack{0.1f, 0.1f, 0.1f}, kGrid{0.88f, 0.88f, 0.88f}, kFront{0.85f, 0.1f, 0.1f},
    kGold{0.95f, 0.7f, 0.05f}, kGrey{0.45f, 0.45f, 0.45f};

Rgb kind_colour(const std::string& k) {
  if (k == "sh") return {0.95f, 0.5f, 0.1f};
  if (k == "ibl") return {0.15f, 0.65f, 0.25f};
  if (k == "mc") return {0.55f, 0.25f, 0.75f};
  return {0.15f, 0.4f, 0.8f};
}
const char* kind_shape(const std::string& k) {
  if (k == "sh") return "square";
  if (k == "ibl") return "triangle";
  if (k == "mc") return "diamond";
  return "circle";
}
const char* kind_name(const std::string& k) {
  if (k == "sh") return "SH PRT (CPU, per pixel)";
  if (k == "ibl") return "IBL, no shadows (CPU)";
  if (k == "mc") return "Monte Carlo, equal time";
  return "Trillium settings";
}

struct Line {
  double x0, y0, x1, y1;
  Rgb c;
  double w;
  bool dashed;
};
struct Marker {
  double x, y;
  std::string shape;
  double r;
  Rgb fill;
  bool filled;
  Rgb stroke;
  double sw;
};
struct Text {
  double x, y;
  std::string s;
  double size;
  int anchor;  // 0 start, 1 middle, 2 end
  bool vertical;
  Rgb c;
};
struct Scene2 {
  std::vector<Line> lines;
  std::vector<Marker> markers;
  std::vector<Text> texts;
};

std::string decade_label(int e) {
  if (e >= 0 && e <= 4) return fmt::format("{}", (long long)std::llround(std::pow(10.0, e)));
  if (e < 0 && e >= -3) return fmt::format("{:.{}f}", std::pow(10.0, e), -e);
  return fmt::format("1e{}", e);
}

bool plottable(double x, double y, bool log_x) {
  return (x > 0 || !log_x) && y > 0 && std::isfinite(x) && std::isfinite(y);
}

// A series' colour: a qualitative palette, repeated past its end.
Rgb series_colour(size_t i) {
  constexpr Rgb kPalette[] = {{0.15f, 0.4f, 0.8f},   {0.85f, 0.35f, 0.1f}, {0.2f, 0.6f, 0.3f},
                              {0.55f, 0.25f, 0.75f}, {0.6f, 0.45f, 0.2f},  {0.1f, 0.6f, 0.65f}};
  return kPalette[i % std::size(kPalette)];
}

Scene2 layout(const PlotSpec& s) {
  Scene2 g;
  const double left = 90, right = 280, top = 50, bottom = 70;
  const double pw = s.width - left - right, ph = s.height - top - bottom;
  std::vector<PlotPoint> pts;
  for (const PlotPoint& p : s.points)
    if (plottable(p.x, p.y, s.log_x)) pts.push_back(p);
  std::vector<PlotSeries> curves;
  for (const PlotSeries& c : s.series) {
    PlotSeries kept{c.label, {}};
    for (const auto& [x, y] : c.points)
      if (plottable(x, y, s.log_x)) kept.points.emplace_back(x, y);
    std::sort(kept.points.begin(), kept.points.end());
    if (!kept.points.empty()) curves.push_back(std::move(kept));
  }
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  auto extend = [&](double x, double y) {
    xmin = std::min(xmin, x), xmax = std::max(xmax, x);
    ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  };
  for (const PlotPoint& p : pts) extend(p.x, p.y);
  for (const PlotSeries& c : curves)
    for (const auto& [x, y] : c.points) extend(x, y);
  if (!std::isfinite(xmin)) xmin = 1, xmax = 10, ymin = 1, ymax = 10;
  const bool floor = s.floor_y > 0 && std::isfinite(s.floor_y);
  if (floor) ymin = std::min(ymin, s.floor_y);
  // x: decades (log) or integers with half a step of margin (linear).
  const double lx0 = s.log_x ? std::floor(std::log10(xmin)) : std::floor(xmin) - 0.5;
  const double lx1 = s.log_x ? std::max(lx0 + 1, std::ceil(std::log10(xmax)))
                             : std::max(lx0 + 1.0, std::ceil(xmax) + 0.5);
  const int ey0 = int(std::floor(std::log10(ymin))),
            ey1 = std::max(ey0 + 1, int(std::ceil(std::log10(ymax))));
  auto X = [&](double x) {
    return left + pw * ((s.log_x ? std::log10(x) : x) - lx0) / (lx1 - lx0);
  };
  auto Y = [&](double y) { return top + ph * (1.0 - (std::log10(y) - ey0) / (ey1 - ey0)); };
  for (int e = int(std::ceil(lx0)); e <= int(std::floor(lx1)); ++e) {
    const double x = s.log_x ? std::pow(10, e) : double(e);
    g.lines.push_back({X(x), top, X(x), top + ph, kGrid, 1, false});
    g.texts.push_back({X(x), top + ph + 20, s.log_x ? decade_label(e) : fmt::format("{}", e), 13, 1,
                       false, kBlack});
  }
  for (int e = ey0; e <= ey1; ++e) {
    g.lines.push_back({left, Y(std::pow(10, e)), left + pw, Y(std::pow(10, e)), kGrid, 1, false});
    g.texts.push_back({left - 8, Y(std::pow(10, e)) - 6, decade_label(e), 13, 2, false, kBlack});
  }
  g.lines.push_back({left, top + ph, left + pw, top + ph, kBlack, 1.5, false});
  g.lines.push_back({left, top, left, top + ph, kBlack, 1.5, false});
  g.texts.push_back(
      {left + pw / 2, top + ph + 45, s.x_label + (s.log_x ? " (log)" : ""), 14, 1, false, kBlack});
  g.texts.push_back({22, top + ph / 2, s.y_label + " (log)", 14, 1, true, kBlack});
  g.texts.push_back({left + pw / 2, 18, s.title, 16, 1, false, kBlack});
  // The front as a staircase: sorted by x, each step down to the next point's error.
  std::vector<PlotPoint> front;
  for (const PlotPoint& p : pts)
    if (p.front) front.push_back(p);
  std::sort(front.begin(), front.end(), [](auto& a, auto& b) { return a.x < b.x; });
  for (size_t i = 0; i + 1 < front.size(); ++i) {
    g.lines.push_back(
        {X(front[i].x), Y(front[i].y), X(front[i + 1].x), Y(front[i].y), kFront, 1.5, true});
    g.lines.push_back({X(front[i + 1].x), Y(front[i].y), X(front[i + 1].x), Y(front[i + 1].y),
                       kFront, 1.5, true});
  }
  for (const PlotPoint& p : pts) {
    const Rgb c = kind_colour(p.kind);
    g.markers.push_back({X(p.x), Y(p.y), kind_shape(p.kind), 6, c, true, kBlack, 0.8});
    if (p.front) {
      g.markers.push_back({X(p.x), Y(p.y), "circle", 10, c, false, kFront, 2});
      g.texts.push_back({X(p.x) + 12, Y(p.y) - 14, p.label, 11, 0, false, kBlack});
    }
    if (p.paper) {
      g.markers.push_back({X(p.x), Y(p.y), "circle", 14, c, false, kGold, 3});
      if (!p.front)
        g.texts.push_back({X(p.x) + 16, Y(p.y) - 14, p.label + " (paper)", 11, 0, false, kBlack});
    }
  }
  for (size_t i = 0; i < curves.size(); ++i) {
    const Rgb c = series_colour(i);
    const auto& p = curves[i].points;
    for (size_t j = 0; j + 1 < p.size(); ++j)
      g.lines.push_back(
          {X(p[j].first), Y(p[j].second), X(p[j + 1].first), Y(p[j + 1].second), c, 2, false});
    for (const auto& [x, y] : p)
      g.markers.push_back({X(x), Y(y), "circle", 5, c, true, kBlack, 0.8});
  }
  if (floor) {
    g.lines.push_back({left, Y(s.floor_y), left + pw, Y(s.floor_y), kGrey, 1.5, true});
    g.texts.push_back({left + pw - 4, Y(s.floor_y) + 6, s.floor_label, 11, 2, false, kGrey});
  }
  // Legend: the series, or the kinds, the front and the paper's point.
  double ly = top + 10;
  const double lx = left + pw + 25;
  if (!curves.empty()) {
    for (size_t i = 0; i < curves.size(); ++i) {
      g.lines.push_back({lx - 10, ly, lx + 10, ly, series_colour(i), 2, false});
      g.markers.push_back({lx, ly, "circle", 5, series_colour(i), true, kBlack, 0.8});
      g.texts.push_back({lx + 16, ly - 6, curves[i].label, 12, 0, false, kBlack});
      ly += 24;
    }
    return g;
  }
  for (const char* k : {"prt", "sh", "ibl", "mc"}) {
    g.markers.push_back({lx, ly, kind_shape(k), 6, kind_colour(k), true, kBlack, 0.8});
    g.texts.push_back({lx + 14, ly - 6, kind_name(k), 12, 0, false, kBlack});
    ly += 24;
  }
  g.markers.push_back({lx, ly, "circle", 10, kBlack, false, kFront, 2});
  g.lines.push_back({lx - 10, ly + 16, lx + 10, ly + 16, kFront, 1.5, true});
  g.texts.push_back({lx + 14, ly - 6, "Pareto front (lower is better)", 12, 0, false, kBlack});
  ly += 36;
  g.markers.push_back({lx, ly, "circle", 14, kBlack, false, kGold, 3});
  g.texts.push_back({lx + 20, ly - 6, "paper: dense level 1, table", 12, 0, false, kBlack});
  return g;
}

std::string svg_colour(Rgb c) {
  return fmt::format("#{:02x}{:02x}{:02x}", int(c.r * 255 + 0.5f), int(c.g * 255 + 0.5f),
                     int(c.b * 255 + 0.5f));
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string svg_shape(const Marker& m) {
  const std::string style =
      fmt::format("fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\"",
                  m.filled ? svg_colour(m.fill) : "none", svg_colour(m.stroke), m.sw);
  if (m.shape == "circle")
    return fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{}\" {}/>\n", m.x, m.y, m.r, style);
  if (m.shape == "square")
    return fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{}\" height=\"{}\" {}/>\n",
                       m.x - m.r, m.y - m.r, 2 * m.r, 2 * m.r, style);
  if (m.shape == "triangle")
    return fmt::format("<polygon points=\"{:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f}\" {}/>\n", m.x,
                       m.y - m.r * 1.2, m.x - m.r * 1.1, m.y + m.r * 0.8, m.x + m.r * 1.1,
                       m.y + m.r * 0.8, style);
  return fmt::format(
      "<polygon points=\"{:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f} {:.2f},{:.2f}\" {}/>\n", m.x,
      m.y - m.r * 1.3, m.x + m.r * 1.3, m.y, m.x, m.y + m.r * 1.3, m.x - m.r * 1.3, m.y, style);
}

bool inside(const std::string& shape, double dx, double dy, double r) {
  if (r <= 0) return false;
  if (shape == "circle") return dx * dx + dy * dy <= r * r;
  if (shape == "square") return std::fabs(dx) <= r && std::fabs(dy) <= r;
  if (shape == "diamond") return std::fabs(dx) + std::fabs(dy) <= 1.3 * r;
  // Triangle (apex up): inside the three half-planes.
  const double top = -1.2 * r, base = 0.8 * r, half = 1.1 * r;
  if (dy > base || dy < top) return false;
  return std::fabs(dx) <= half * (dy - top) / (base - top);
}

class Canvas {
 public:
  Canvas(int w, int h, double scale) : img_(w, h, 3), s_(scale) {
    std::fill(img_.data.begin(), img_.data.end(), 1.0f);
  }
  void put(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= img_.width || y >= img_.height) return;
    img_.at(x, y, 0) = c.r;
    img_.at(x, y, 1) = c.g;
    img_.at(x, y, 2) = c.b;
  }
  void disc(double cx, double cy, double r, Rgb c) {
    for (int y = int(std::floor(cy - r)); y <= int(std::ceil(cy + r)); ++y)
      for (int x = int(std::floor(cx - r)); x <= int(std::ceil(cx + r)); ++x)
        if ((x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy) <= r * r)
          put(x, y, c);
  }
  void line(const Line& l) {
    const double x0 = l.x0 * s_, y0 = l.y0 * s_, x1 = l.x1 * s_, y1 = l.y1 * s_;
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int steps = std::max(1, int(len * 2));
    const double r = std::max(0.5, 0.5 * l.w * s_);
    for (int i = 0; i <= steps; ++i) {
      const double t = double(i) / steps;
      if (l.dashed && std::fmod(t * len, 12.0 * s_) > 7.0 * s_) continue;
      disc(x0 + t * (x1 - x0), y0 + t * (y1 - y0), r, l.c);
    }
  }
  void marker(const Marker& m) {
    const double cx = m.x * s_, cy = m.y * s_, r = m.r * s_, sw = m.sw * s_;
    const double ext = 1.4 * r + sw;
    for (int y = int(cy - ext); y <= int(cy + ext); ++y) {
      for (int x = int(cx - ext); x <= int(cx + ext); ++x) {
        const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
        const bool in_outer = inside(m.shape, dx, dy, r + sw / 2);
        const bool in_inner = inside(m.shape, dx, dy, r - sw / 2);
        if (in_inner && m.filled)
          put(x, y, m.fill);
        else if (in_outer && !in_inner)
          put(x, y, m.stroke);
      }
    }
  }
  void text(const Text& t) {
    std::vector<char> str(t.s.begin(), t.s.end());
    str.push_back('\0');
    // stb_easy_font: glyphs about 7 units tall on a 6-unit advance; 16-byte vertices (x, y, z,
    // RGBA), four per quad.
    static thread_local std::vector<char> buf(1 << 20);
    unsigned char col[4] = {0, 0, 0, 255};
    const int quads = stb_easy_font_print(0, 0, str.data(), col, buf.data(), int(buf.size()));
    const double k = t.size / 9.0 * s_;
    const double w = stb_easy_font_width(str.data()) * k;
    const double shift = t.anchor == 0 ? 0 : t.anchor == 1 ? -w / 2 : -w;
    for (int q = 0; q < quads; ++q) {
      float v[4][4];
      std::memcpy(v, buf.data() + q * 64, 64);
      const double qx0 = v[0][0] * k + shift, qy0 = v[0][1] * k, qx1 = v[2][0] * k + shift,
                   qy1 = v[2][1] * k;
      for (double yy = std::min(qy0, qy1); yy < std::max(qy0, qy1); yy += 0.5) {
        for (double xx = std::min(qx0, qx1); xx < std::max(qx0, qx1); xx += 0.5) {
          if (t.vertical)
            put(int(t.x * s_ + yy), int(t.y * s_ - xx), t.c);
          else
            put(int(t.x * s_ + xx), int(t.y * s_ + yy), t.c);
        }
      }
    }
  }
  const image::Image& image() const { return img_; }

 private:
  image::Image img_;
  double s_;
};

}  // namespace

std::string plot_svg(const PlotSpec& spec) {
  const Scene2 g = layout(spec);
  std::string o = fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\" font-family=\"sans-serif\">\n"
      "<rect width=\"{0}\" height=\"{1}\" fill=\"white\"/>\n",
      spec.width, spec.height);
  for (const Line& l : g.lines) {
    o += fmt::format(
        "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" "
        "stroke-width=\"{}\"{}/>\n",
        l.x0, l.y0, l.x1, l.y1, svg_colour(l.c), l.w, l.dashed ? " stroke-dasharray=\"7 5\"" : "");
  }
  for (const Marker& m : g.markers) o += svg_shape(m);
  for (const Text& t : g.texts) {
    const char* anchor = t.anchor == 0 ? "start" : t.anchor == 1 ? "middle" : "end";
    // The layout gives the top of the text (as stb_easy_font draws it); SVG's y is the baseline.
    const double base = t.y + 0.8 * t.size;
    o += t.vertical ? fmt::format(
                          "<text x=\"{0:.2f}\" y=\"{1:.2f}\" font-size=\"{2}\" text-anchor=\"{3}\" "
                          "fill=\"{4}\" transform=\"rotate(-90 {0:.2f} {1:.2f})\">{5}</text>\n",
                          t.x + 0.8 * t.size, t.y, t.size, anchor, svg_colour(t.c), xml_escape(t.s))
                    : fmt::format(
                          "<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"{}\" text-anchor=\"{}\" "
                          "fill=\"{}\">{}</text>\n",
                          t.x, base, t.size, anchor, svg_colour(t.c), xml_escape(t.s));
  }
  return o + "</svg>\n";
}

image::Image plot_image(const PlotSpec& spec) {
  constexpr int kSuper = 2;
  const Scene2 g = layout(spec);
  Canvas c(spec.width * kSuper, spec.height * kSuper, kSuper);
  for (const Line& l : g.lines) c.line(l);
  for (const Marker& m : g.markers) c.marker(m);
  for (const Text& t : g.texts) c.text(t);
  // Box-downsample the supersampled canvas (display values; the average is a mild blur).
  image::Image out(spec.width, spec.height, 3);
  const image::Image& big = c.image();
  for (int y = 0; y < spec.height; ++y)
    for (int x = 0; x < spec.width; ++x)
      for (int ch = 0; ch < 3; ++ch) {
        float s = 0;
        for (int j = 0; j < kSuper; ++j)
          for (int i = 0; i < kSuper; ++i) s += big.at(x * kSuper + i, y * kSuper + j, ch);
        out.at(x, y, ch) = s / (kSuper * kSuper);
      }
  return out;
}

void write_plot(const PlotSpec& spec, const std::filesystem::path& stem) {
  format::write_file_atomically(stem.string() + ".svg", plot_svg(spec));
  image::write_png(stem.string() + ".png", plot_image(spec),
                   {{"software", "trillium sweep"}, {"title", spec.title}});
}

}  // namespace trillium::sweep
