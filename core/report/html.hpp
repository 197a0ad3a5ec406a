// report.html: one self-contained page per run folder.
//
// The page carries everything it shows: CSS in one <style> element, figures as
// data:image/png;base64 URIs. It has no scripts and no links, fonts or images from elsewhere, so it
// opens the same from a CI artefact, an e-mail or an offline laptop. Sections appear in the order
// they are added; every text given here is HTML-escaped.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/report/table.hpp"

namespace sb::report {

// One line of a metrics block: "key  value unit". A numeric value is written with precision
// digits after the point (format_number, kFixed).
struct Metric {
  std::string key;
  Cell value;
  std::string unit;   // e.g. "m", "deg", "ms"; empty for none
  int precision = 3;  // 0 to 17, for numeric values only
};

// A pass/fail gate, e.g. {"ATE RMSE < 0.10 m", true, "0.042 m"}.
struct Gate {
  std::string name;
  bool passed = false;
  std::string detail;  // the measured value or the reason; may be empty
};

class HtmlReport {
 public:
  // title is the page's <title> and its <h1>.
  explicit HtmlReport(std::string title);

  // <h2> (level 2) to <h4> (level 4). Throws std::invalid_argument for other levels.
  HtmlReport& heading(const std::string& text, int level = 2);
  // A paragraph of plain text; line breaks in text are kept.
  HtmlReport& paragraph(const std::string& text);
  // The table as Table::to_html writes it.
  HtmlReport& table(const Table& table);
  // A PNG figure (the bytes line_plot, box_plot or image_figure return) embedded as a
  // data:image/png;base64 URI, with the caption below it and as the image's alt text. Throws
  // std::invalid_argument when png does not start with the PNG signature.
  HtmlReport& figure(const std::vector<std::uint8_t>& png, const std::string& caption);
  // A key/value block (a <dl>), with an optional heading above it.
  HtmlReport& metrics(const std::vector<Metric>& metrics, const std::string& title = {});
  // A list of PASS/FAIL badges, one per gate, after a summary line "N of M gates passed". An empty
  // list says "no gates".
  HtmlReport& gates(const std::vector<Gate>& gates, const std::string& title = "Gates");

  // The whole page, from <!DOCTYPE html> to </html>.
  std::string to_html() const;
  // Writes to_html() to path (normally RUN_FOLDER/report.html) through io::write_file_atomic: the
  // file appears whole or not at all. Throws InputError naming path when it cannot be written.
  void write(const std::filesystem::path& path) const;

 private:
  std::string title_;
  std::string body_;
};

// Text with &, <, >, " and ' replaced by character references, safe in HTML element content and
// in quoted attribute values.
std::string html_escape(const std::string& text);

}  // namespace sb::report
