// Pareto front, the CSV / Markdown / JSON writers and the plots (pipeline/sweep/pareto.h,
// tables.h, plot.h).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "format/image/image.h"
#include "pipeline/sweep/convergence.h"
#include "pipeline/sweep/pareto.h"
#include "pipeline/sweep/plot.h"
#include "pipeline/sweep/tables.h"
#include "tests/pipeline/sweep/xml_check.h"

namespace trillium::sweep {
namespace {

TEST(Pareto, KeepsTheUndominated) {
  // (time, error): a is best in time, c best in error, b between; d dominated by b; e invalid.
  const std::vector<Point2> p = {{1, 10}, {2, 5}, {5, 1}, {3, 6}, {0.5, 0.5, false}, {NAN, 0.1}};
  EXPECT_EQ(pareto_front(p), (std::vector<bool>{true, true, true, false, false, false}));
}

TEST(Pareto, TiesAndSingleAxisDominance) {
  // Equal points are both on the front; (2, 5) is dominated by (1, 5) (equal error, less time).
  const std::vector<Point2> p = {{1, 5}, {1, 5}, {2, 5}, {1, 6}};
  EXPECT_EQ(pareto_front(p), (std::vector<bool>{true, true, false, false}));
  EXPECT_TRUE(pareto_front({}).empty());
}

std::vector<Row> sample_rows() {
  Row a;
  a.set("name", std::string("paper-d1"));
  a.set("kind", std::string("prt"));
  a.set("relmse", 0.0125);
  a.set("object_bytes", 273744.0);
  a.set("rotation_grid", std::string("hopf 1,12"));
  a.set("note", std::string("a \"quoted\" note, with a comma | and a bar"));
  a.set("paper", true);
  Row b;
  b.set("name", std::string("sh-order3"));
  b.set("kind", std::string("sh"));
  b.set("relmse", 0.25);
  return {a, b};
}

TEST(Tables, CsvHasEveryColumnAndRoundTrips) {
  const std::vector<Row> rows = sample_rows();
  const std::vector<std::vector<std::string>> t = parse_csv(to_csv(rows));
  ASSERT_EQ(t.size(), 3u);
  ASSERT_EQ(t[0].size(), columns().size());
  for (size_t i = 0; i < columns().size(); ++i) EXPECT_EQ(t[0][i], columns()[i].name);
  auto col = [&](const std::string& name) {
    for (size_t i = 0; i < t[0].size(); ++i)
      if (t[0][i] == name) return i;
    return size_t(-1);
  };
  EXPECT_EQ(t[1][col("name")], "paper-d1");
  EXPECT_EQ(t[1][col("rotation_grid")], "hopf 1,12");
  EXPECT_EQ(t[1][col("note")], "a \"quoted\" note, with a comma | and a bar");
  EXPECT_EQ(t[1][col("object_bytes")], "273744");
  EXPECT_DOUBLE_EQ(std::stod(t[1][col("relmse")]), 0.0125);
  EXPECT_EQ(t[1][col("paper")], "1");
  EXPECT_EQ(t[2][col("object_bytes")], "");  // not applicable: empty
  for (const auto& r : t) EXPECT_EQ(r.size(), columns().size());
}

TEST(Tables, CellText) {
  EXPECT_EQ(cell_text(Cell(3.0)), "3");
  EXPECT_EQ(cell_text(Cell(0.000123456789)), "0.000123457");
  EXPECT_EQ(cell_text(Cell(INFINITY)), "inf");
  EXPECT_EQ(cell_text(Cell()), "");
  EXPECT_EQ(cell_text(Cell(false)), "0");
}

TEST(Tables, MarkdownTable) {
  const std::string md = to_markdown(sample_rows(), "title", "the notes\n");
  EXPECT_EQ(md.rfind("# title\n", 0), 0u);
  EXPECT_NE(md.find("| setting | kind |"), std::string::npos);
  EXPECT_NE(md.find("|---|"), std::string::npos);
  EXPECT_NE(md.find("**paper-d1** (paper)"), std::string::npos);
  EXPECT_NE(md.find("\\|"), std::string::npos);        // the note's bar is escaped
  EXPECT_NE(md.find("| 267.3 |"), std::string::npos);  // bytes as KiB
  EXPECT_NE(md.find("the notes"), std::string::npos);
  size_t lines = 0;
  for (char c : md.substr(0, md.find("the notes"))) lines += c == '\n';
  EXPECT_EQ(lines, 2u + 2u + 2u + 1u);  // title, blank, header, rule, 2 rows, blank
}

TEST(Tables, JsonUsesNullForEmpty) {
  const nlohmann::json j = to_json(sample_rows());
  ASSERT_EQ(j.size(), 2u);
  EXPECT_TRUE(j[1]["object_bytes"].is_null());
  EXPECT_EQ(j[0]["paper"], true);
  EXPECT_DOUBLE_EQ(j[0]["relmse"].get<double>(), 0.0125);
}

PlotSpec sample_plot() {
  PlotSpec s;
  s.title = "Error <&> time";
  s.x_label = "frame time, ms";
  s.y_label = "relative MSE";
  s.points = {{1.5, 0.01, "a", "prt", true, true},
              {30, 0.001, "b", "prt", true, false},
              {100, 0.02, "c", "sh", false, false},
              {5, 0.5, "d", "ibl", false, false},
              {0, 0.1, "zero is left out", "mc", false, false}};
  return s;
}

TEST(Plot, SvgIsWellFormed) {
  const std::string svg = plot_svg(sample_plot());
  EXPECT_EQ(test::xml_problem(svg), "");
  EXPECT_NE(svg.find("Error &lt;&amp;&gt; time"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);  // the front
  EXPECT_NE(svg.find("<rect"), std::string::npos);             // the SH square marker
  EXPECT_EQ(svg.find("zero is left out"), std::string::npos);
  EXPECT_NE(test::xml_problem("<svg><g></svg>"), "");  // the checker can fail
}

// The truth's noise floor: a labelled line, and the axis reaches down to it even below every
// point (1e-5 here, the lowest point 1e-3).
TEST(Plot, FloorLineIsDrawnAndInRange) {
  PlotSpec s = sample_plot();
  EXPECT_EQ(plot_svg(s).find("own noise"), std::string::npos);
  s.floor_y = 1e-5;
  s.floor_label = "the reference's own noise (50.0 dB)";
  const std::string svg = plot_svg(s);
  EXPECT_EQ(test::xml_problem(svg), "");
  EXPECT_NE(svg.find("own noise (50.0 dB)"), std::string::npos);
  EXPECT_NE(svg.find(">1e-5<"), std::string::npos) << "the y axis does not reach the floor";
}

TEST(Plot, PngDecodesAndHasInk) {
  const PlotSpec s = sample_plot();
  const std::filesystem::path stem = std::filesystem::path(::testing::TempDir()) / "sweep-plot";
  write_plot(s, stem);
  const image::Image img = image::read_image(stem.string() + ".png", false);
  EXPECT_EQ(img.width, s.width);
  EXPECT_EQ(img.height, s.height);
  size_t dark = 0, red = 0;
  for (size_t p = 0; p < img.pixel_count(); ++p) {
    const float r = img.data[p * img.channels], g = img.data[p * img.channels + 1];
    dark += r < 0.3f && g < 0.3f;
    red += r > 0.7f && g < 0.3f;
  }
  EXPECT_GT(dark, 1000u);  // axes and text
  EXPECT_GT(red, 50u);     // the front
  EXPECT_EQ(test::xml_problem(plot_svg(s)), "");
  EXPECT_TRUE(std::filesystem::exists(stem.string() + ".svg"));
}

// The convergence curves: rows that differ only in level form a series; a lone level, a
// baseline and a row without an error do not.
Row prt_row(const std::string& mode, const std::string& budget, double level, double relmse) {
  Row r;
  r.set("kind", std::string("prt"));
  r.set("mode", mode);
  r.set("budget", budget);
  r.set("encoding", std::string("snorm16"));
  r.set("level", level);
  r.set("relmse", relmse);
  return r;
}

TEST(Convergence, SeriesAreTheSettingsThatDifferOnlyInLevel) {
  std::vector<Row> rows = {prt_row("wavelet-lookup", "coeffs 64", 2, 0.02),
                           prt_row("wavelet-lookup", "coeffs 64", 3, 0.008),
                           prt_row("paper", "dense 1", 1, 0.01),
                           prt_row("wavelet-lookup", "coeffs 16", 3, 0.01),
                           prt_row("wavelet-lookup", "coeffs 16", 4, 0.009),
                           prt_row("wavelet-lookup", "coeffs 64", 4, 0.004),
                           prt_row("wavelet-lookup", "coeffs 64", 5, NAN)};
  Row sh;
  sh.set("kind", std::string("sh"));
  sh.set("level", 3.0);
  sh.set("relmse", 0.1);
  rows.push_back(sh);
  std::vector<PlotSeries> s = level_series(rows);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].label, "wavelet-lookup, coeffs 64");
  ASSERT_EQ(s[0].points.size(), 3u);
  EXPECT_EQ(s[0].points[2], std::make_pair(4.0, 0.004));
  EXPECT_EQ(s[1].label, "wavelet-lookup, coeffs 16");
  // A column other than mode and budget that tells series apart is named in the labels.
  rows[3].set("encoding", std::string("snorm8"));
  rows[4].set("encoding", std::string("snorm8"));
  s = level_series(rows);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[1].label, "wavelet-lookup, coeffs 16, encoding snorm8");
  rows.resize(1);
  EXPECT_TRUE(level_series(rows).empty());
}

TEST(Plot, SeriesOnALinearLevelAxis) {
  PlotSpec s;
  s.title = "Error vs level";
  s.x_label = "basis level";
  s.y_label = "relative MSE";
  s.log_x = false;
  s.series = {{"lookup, coeffs 64", {{3, 0.008}, {2, 0.02}, {4, 0.004}}},
              {"lookup, coeffs 16", {{3, 0.01}, {4, 0.009}}}};
  s.floor_y = 0.001;
  s.floor_label = "the reference's own noise";
  const std::string svg = plot_svg(s);
  EXPECT_EQ(test::xml_problem(svg), "");
  for (const char* tick : {">2<", ">3<", ">4<"}) EXPECT_NE(svg.find(tick), std::string::npos);
  EXPECT_EQ(svg.find("(log)</text>"), svg.rfind("(log)</text>")) << "only y is logarithmic";
  EXPECT_NE(svg.find("lookup, coeffs 64"), std::string::npos);
  EXPECT_EQ(svg.find("Pareto front"), std::string::npos) << "series replace the kinds' legend";
  // 2 + 1 segments joining the points, each a solid line of width 2.
  size_t segments = 0;
  for (size_t at = svg.find("stroke-width=\"2\"/>"); at != std::string::npos;
       at = svg.find("stroke-width=\"2\"/>", at + 1))
    ++segments;
  EXPECT_EQ(segments, 3u + 2u);  // and one legend swatch per series
}

}  // namespace
}  // namespace trillium::sweep
