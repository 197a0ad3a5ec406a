#include "core/report/html.hpp"

#include <stdexcept>

#include "core/io/atomic_file.hpp"
#include "core/report/base64.hpp"

namespace sb::report {

namespace {

// System fonts only: a named web font would be a fetch from elsewhere.
constexpr const char* kStyle = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, Helvetica, Arial, sans-serif;
       max-width: 62rem; margin: 2rem auto; padding: 0 1rem; color: #1f2328; line-height: 1.45; }
h1 { font-size: 1.8rem; border-bottom: 1px solid #d0d7de; padding-bottom: .3rem; }
h2 { font-size: 1.35rem; margin-top: 2rem; }
h3, h4 { font-size: 1.1rem; }
p { white-space: pre-line; }
table { border-collapse: collapse; margin: 1rem 0; font-variant-numeric: tabular-nums; }
caption { text-align: left; font-weight: 600; padding-bottom: .3rem; }
th, td { border: 1px solid #d0d7de; padding: .25rem .6rem; text-align: left; vertical-align: top; }
th { background: #f6f8fa; }
.num { text-align: right; }
figure { margin: 1rem 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #d0d7de; }
figcaption { color: #57606a; font-size: .92rem; margin-top: .3rem; }
dl.metrics { display: grid; grid-template-columns: max-content auto; gap: .2rem 1.2rem; }
dl.metrics dt { font-weight: 600; }
dl.metrics dd { margin: 0; font-variant-numeric: tabular-nums; }
ul.gates { list-style: none; padding: 0; }
ul.gates li { margin: .25rem 0; }
.badge { display: inline-block; min-width: 3rem; text-align: center; border-radius: .3rem;
         padding: .05rem .4rem; margin-right: .5rem; font-weight: 700; font-size: .85rem;
         color: #fff; }
.pass { background: #1a7f37; }
.fail { background: #cf222e; }
.detail { color: #57606a; }
)";

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

HtmlReport& HtmlReport::heading(const std::string& text, int level) {
  if (level < 2 || level > 4) {
    throw std::invalid_argument("HtmlReport::heading: level " + std::to_string(level) + " for '" +
                                text + "'; expected 2 to 4 (level 1 is the title)");
  }
  const std::string tag = "h" + std::to_string(level);
  body_ += "<" + tag + ">" + html_escape(text) + "</" + tag + ">\n";
  return *this;
}

HtmlReport& HtmlReport::paragraph(const std::string& text) {
  body_ += "<p>" + html_escape(text) + "</p>\n";
  return *this;
}

HtmlReport& HtmlReport::table(const Table& table) {
  body_ += table.to_html();
  return *this;
}

HtmlReport& HtmlReport::figure(const std::vector<std::uint8_t>& png, const std::string& caption) {
  static constexpr std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (png.size() < 8 || !std::equal(kSignature, kSignature + 8, png.begin())) {
    throw std::invalid_argument("HtmlReport::figure '" + caption +
                                "': " + std::to_string(png.size()) +
                                " bytes that are not a PNG image (no PNG signature); pass the "
                                "bytes line_plot, box_plot or image_figure return");
  }
  const std::string alt = html_escape(caption);
  body_ +=
      "<figure><img alt=\"" + alt + "\" src=\"data:image/png;base64," + base64_encode(png) + "\">";
  if (!caption.empty()) body_ += "<figcaption>" + alt + "</figcaption>";
  body_ += "</figure>\n";
  return *this;
}

HtmlReport& HtmlReport::metrics(const std::vector<Metric>& metrics, const std::string& title) {
  if (!title.empty()) heading(title, 3);
  body_ += "<dl class=\"metrics\">\n";
  for (const auto& m : metrics) {
    std::string value;
    if (const auto* text = std::get_if<std::string>(&m.value)) {
      value = *text;
    } else {
      value = format_number(std::get<double>(m.value), NumberFormat::kFixed, m.precision);
    }
    if (!m.unit.empty()) value += " " + m.unit;
    body_ += "<dt>" + html_escape(m.key) + "</dt><dd>" + html_escape(value) + "</dd>\n";
  }
  body_ += "</dl>\n";
  return *this;
}

HtmlReport& HtmlReport::gates(const std::vector<Gate>& gates, const std::string& title) {
  if (!title.empty()) heading(title, 2);
  std::size_t passed = 0;
  for (const auto& g : gates) passed += g.passed;
  if (gates.empty()) {
    body_ += "<p>no gates</p>\n";
    return *this;
  }
  body_ += "<p>" + std::to_string(passed) + " of " + std::to_string(gates.size()) +
           " gates passed</p>\n<ul class=\"gates\">\n";
  for (const auto& g : gates) {
    body_ += g.passed ? "<li><span class=\"badge pass\">PASS</span>"
                      : "<li><span class=\"badge fail\">FAIL</span>";
    body_ += html_escape(g.name);
    if (!g.detail.empty()) body_ += " <span class=\"detail\">" + html_escape(g.detail) + "</span>";
    body_ += "</li>\n";
  }
  body_ += "</ul>\n";
  return *this;
}

std::string HtmlReport::to_html() const {
  const std::string title = html_escape(title_);
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         title + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n<h1>" + title +
         "</h1>\n" + body_ + "</body>\n</html>\n";
}

void HtmlReport::write(const std::filesystem::path& path) const {
  io::write_file_atomic(path, to_html());
}

}  // namespace sb::report
