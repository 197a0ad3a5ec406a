#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/report/format.hpp"
#include "core/report/table.hpp"

namespace sb::report {
namespace {

TEST(ReportTable, CsvQuotesCommasQuotesAndNewlines) {
  Table t("ignored in CSV");
  t.add_column("name").add_column("note").add_column("value", NumberFormat::kFixed, 2);
  t.add_row({std::string("a,b"), std::string("say \"hi\""), 1.5});
  t.add_row({std::string("line1\nline2"), std::string("plain"), -0.001});
  t.add_row({std::string("cr\rhere"), std::string(""), 12.345});
  EXPECT_EQ(t.to_csv(),
            "name,note,value\r\n"
            "\"a,b\",\"say \"\"hi\"\"\",1.50\r\n"
            "\"line1\nline2\",plain,0.00\r\n"
            "\"cr\rhere\",,12.35\r\n");
}

TEST(ReportTable, MarkdownTwoByTwoExactText) {
  Table t("Results");
  t.add_column("estimator").add_column("ATE [m]", NumberFormat::kFixed, 3);
  t.add_row({std::string("icp"), 0.1234});
  t.add_row({std::string("gicp"), 0.05});
  EXPECT_EQ(t.to_markdown(),
            "**Results**\n"
            "\n"
            "| estimator | ATE [m] |\n"
            "| :-------- | ------: |\n"
            "| icp       |   0.123 |\n"
            "| gicp      |   0.050 |\n");
}

TEST(ReportTable, MarkdownEscapesPipesAndLineBreaks) {
  Table t;
  t.add_column("a|b");
  t.add_row({std::string("x\ny")});
  EXPECT_EQ(t.to_markdown(),
            "| a\\|b   |\n"
            "| :----- |\n"
            "| x<br>y |\n");
}

TEST(ReportTable, HtmlEscapesTextAndMarksNumbers) {
  Table t("<T&>");
  t.add_column("k").add_column("v", NumberFormat::kGeneral, 4);
  t.add_row({std::string("<b>\"x\"</b>"), 1234567.0});
  const std::string html = t.to_html();
  EXPECT_NE(html.find("<caption>&lt;T&amp;&gt;</caption>"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;b&gt;&quot;x&quot;&lt;/b&gt;</td>"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">1.235e+06</td>"), std::string::npos);
  EXPECT_EQ(html.find("<b>"), std::string::npos);
}

TEST(ReportTable, RejectsRowOfWrongWidthAndLateColumns) {
  Table t("errors");
  t.add_column("a").add_column("b");
  EXPECT_THROW(t.add_row({1.0}), std::invalid_argument);
  t.add_row({1.0, 2.0});
  EXPECT_THROW(t.add_column("c"), std::logic_error);
  EXPECT_THROW(Table().add_column("p", NumberFormat::kFixed, 18), std::invalid_argument);
}

TEST(ReportTable, NumberFormatsAreLocaleFreeAndSignClean) {
  EXPECT_EQ(format_number(1.5, NumberFormat::kFixed, 3), "1.500");
  EXPECT_EQ(format_number(-0.0004, NumberFormat::kFixed, 3), "0.000");
  EXPECT_EQ(format_number(-0.0, NumberFormat::kGeneral, 3), "0");
  EXPECT_EQ(format_number(1500.0, NumberFormat::kScientific, 2), "1.50e+03");
  EXPECT_EQ(format_number(0.000123, NumberFormat::kGeneral, 2), "0.00012");
  EXPECT_EQ(format_number(std::nan(""), NumberFormat::kFixed, 3), "nan");
  EXPECT_EQ(format_number(-HUGE_VAL, NumberFormat::kFixed, 3), "-inf");
}

}  // namespace
}  // namespace sb::report
