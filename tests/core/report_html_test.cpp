#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/report/base64.hpp"
#include "core/report/figure.hpp"
#include "core/report/html.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::report {
namespace {

namespace fs = std::filesystem;

PngBytes small_plot() {
  LinePlotOptions o;
  o.width_px = 320;
  o.height_px = 200;
  return line_plot({Series{"a", {0, 1, 2}, {1, 0, 1}}}, o);
}

HtmlReport sample_report(const PngBytes& png) {
  Table t("errors");
  t.add_column("estimator").add_column("ATE [m]");
  t.add_row({std::string("icp"), 0.042});
  HtmlReport r("Run <&> 1");
  r.heading("Summary")
      .paragraph("Trajectory error of one run.\nSee https-free text.")
      .metrics({{"ATE RMSE", 0.0421, "m"}, {"estimator", std::string("icp"), ""}}, "Metrics")
      .table(t)
      .figure(png, "x-y <path>")
      .gates({{"ATE < 0.10 m", true, "0.042 m"}, {"RPE < 1 %", false, "1.7 %"}});
  return r;
}

TEST(ReportHtml, EmbedsFigureAsBase64OfTheExactPngBytes) {
  const PngBytes png = small_plot();
  const std::string html = sample_report(png).to_html();
  const std::string prefix = "src=\"data:image/png;base64,";
  const std::size_t start = html.find(prefix);
  ASSERT_NE(start, std::string::npos);
  const std::size_t from = start + prefix.size();
  const std::size_t end = html.find('"', from);
  ASSERT_NE(end, std::string::npos);
  EXPECT_EQ(base64_decode(html.substr(from, end - from)), png);
  EXPECT_EQ(html.find(prefix, end), std::string::npos);  // exactly one figure
}

TEST(ReportHtml, IsSelfContainedAndEscaped) {
  const std::string html = sample_report(small_plot()).to_html();
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  EXPECT_NE(html.find("<title>Run &lt;&amp;&gt; 1</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Run &lt;&amp;&gt; 1</h1>"), std::string::npos);
  EXPECT_EQ(html.find("<&>"), std::string::npos);
  EXPECT_NE(html.find("<figcaption>x-y &lt;path&gt;</figcaption>"), std::string::npos);
  EXPECT_NE(html.find("<dt>ATE RMSE</dt><dd>0.042 m</dd>"), std::string::npos);
  EXPECT_NE(html.find("1 of 2 gates passed"), std::string::npos);
  EXPECT_NE(html.find("badge pass\">PASS</span>ATE &lt; 0.10 m"), std::string::npos);
  EXPECT_NE(html.find("badge fail\">FAIL</span>RPE &lt; 1 %"), std::string::npos);
}

TEST(ReportHtml, WritesTheSamePageToDisk) {
  const fs::path dir = test::scratch_dir("report-html");
  const HtmlReport r = sample_report(small_plot());
  r.write(dir / "run" / "report.html");
  EXPECT_EQ(io::read_file(dir / "run" / "report.html"), r.to_html());
  EXPECT_FALSE(fs::exists(dir / "run" / "report.html.partial"));
}

TEST(ReportHtml, RejectsBytesThatAreNotPng) {
  HtmlReport r("x");
  EXPECT_THROW(r.figure({1, 2, 3}, "not a png"), std::invalid_argument);
  EXPECT_THROW(r.heading("too deep", 5), std::invalid_argument);
}

// Every writer of core/report goes through io::write_file_atomic: a parent that is a regular file
// throws InputError and leaves nothing behind.
TEST(ReportOutput, ImpossiblePathThrowsAndLeavesNoFile) {
  const fs::path dir = test::scratch_dir("report-impossible");
  const fs::path blocker = dir / "blocker";
  io::write_file_atomic(blocker, "a regular file");
  Table t("t");
  t.add_column("a");
  t.add_row({1.0});
  const PngBytes png = small_plot();
  const HtmlReport r = sample_report(png);
  EXPECT_THROW(r.write(blocker / "report.html"), InputError);
  EXPECT_THROW(t.write_csv(blocker / "table.csv"), InputError);
  EXPECT_THROW(t.write_markdown(blocker / "sub" / "table.md"), InputError);
  EXPECT_THROW(write_png(blocker / "plot.png", png), InputError);
  EXPECT_EQ(io::read_file(blocker), "a regular file");
  std::vector<fs::path> left;
  for (const auto& e : fs::recursive_directory_iterator(dir)) left.push_back(e.path());
  EXPECT_EQ(left, std::vector<fs::path>{blocker});
}

TEST(ReportOutput, TargetThatIsAFolderThrowsAndLeavesNoPartial) {
  const fs::path dir = test::scratch_dir("report-folder-target");
  fs::create_directories(dir / "report.html" / "inside");
  EXPECT_THROW(HtmlReport("x").write(dir / "report.html"), InputError);
  EXPECT_FALSE(fs::exists(dir / "report.html.partial"));
  EXPECT_TRUE(fs::is_directory(dir / "report.html" / "inside"));
}

}  // namespace
}  // namespace sb::report
