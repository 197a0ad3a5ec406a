#include "core/report/table.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/io/atomic_file.hpp"
#include "core/report/html.hpp"

namespace sb::report {

namespace {

std::string quote_csv(const std::string& field) {
  if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
  std::string out = "\"";
  for (const char c : field) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string escape_markdown(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '|') {
      out += "\\|";
    } else if (c == '\r') {
      out += "<br>";
      if (i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else if (c == '\n') {
      out += "<br>";
    } else {
      out += c;
    }
  }
  return out;
}

// Width in characters of UTF-8 text: bytes that do not continue a multi-byte sequence.
std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char c : text) n += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return n;
}

std::string pad(const std::string& text, std::size_t width, bool right_align) {
  const std::size_t w = display_width(text);
  if (w >= width) return text;
  const std::string fill(width - w, ' ');
  return right_align ? fill + text : text + fill;
}

}  // namespace

Table::Table(std::string title) : title_(std::move(title)) {}

Table& Table::add_column(std::string name, NumberFormat format, int precision) {
  return add_column(Column{std::move(name), format, precision});
}

Table& Table::add_column(Column column) {
  if (!rows_.empty()) {
    throw std::logic_error("table '" + title_ + "': column '" + column.name +
                           "' added after the first row; declare all columns first");
  }
  if (column.precision < 0 || column.precision > 17) {
    throw std::invalid_argument("table '" + title_ + "': column '" + column.name +
                                "' has precision " + std::to_string(column.precision) +
                                "; expected 0 to 17");
  }
  columns_.push_back(std::move(column));
  return *this;
}

Table& Table::add_row(std::vector<Cell> cells) {
  if (cells.size() != columns_.size()) {
    throw std::invalid_argument("table '" + title_ + "': row " + std::to_string(rows_.size() + 1) +
                                " has " + std::to_string(cells.size()) + " cells; expected " +
                                std::to_string(columns_.size()) + ", one per column");
  }
  rows_.push_back(std::move(cells));
  return *this;
}

std::string Table::cell_text(std::size_t row, std::size_t column) const {
  const Cell& cell = rows_.at(row).at(column);
  if (const auto* text = std::get_if<std::string>(&cell)) return *text;
  const Column& c = columns_[column];
  return format_number(std::get<double>(cell), c.format, c.precision);
}

bool Table::is_numeric_column(std::size_t column) const {
  if (rows_.empty()) return false;
  for (const auto& row : rows_) {
    if (!std::holds_alternative<double>(row.at(column))) return false;
  }
  return true;
}

std::string Table::to_csv() const {
  std::string out;
  auto record = [&out](const std::vector<std::string>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i > 0) out += ',';
      out += quote_csv(fields[i]);
    }
    out += "\r\n";
  };
  std::vector<std::string> fields;
  for (const auto& c : columns_) fields.push_back(c.name);
  record(fields);
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    fields.clear();
    for (std::size_t c = 0; c < columns_.size(); ++c) fields.push_back(cell_text(r, c));
    record(fields);
  }
  return out;
}

void Table::write_csv(const std::filesystem::path& path) const {
  io::write_file_atomic(path, to_csv());
}

std::string Table::to_markdown() const {
  const std::size_t n = columns_.size();
  std::vector<std::vector<std::string>> text(rows_.size() + 1, std::vector<std::string>(n));
  std::vector<std::size_t> width(n, 3);  // "---" is the shortest delimiter cell
  std::vector<bool> right(n);
  for (std::size_t c = 0; c < n; ++c) {
    right[c] = is_numeric_column(c);
    text[0][c] = escape_markdown(columns_[c].name);
    for (std::size_t r = 0; r < rows_.size(); ++r)
      text[r + 1][c] = escape_markdown(cell_text(r, c));
    for (const auto& line : text) width[c] = std::max(width[c], display_width(line[c]));
  }
  std::string out;
  if (!title_.empty()) out += "**" + escape_markdown(title_) + "**\n\n";
  auto line = [&](const std::vector<std::string>& cells) {
    out += '|';
    for (std::size_t c = 0; c < n; ++c) out += ' ' + pad(cells[c], width[c], right[c]) + " |";
    out += '\n';
  };
  line(text[0]);
  out += '|';
  for (std::size_t c = 0; c < n; ++c) {
    const std::string dashes(width[c] - 1, '-');
    out += right[c] ? ' ' + dashes + ": |" : " :" + dashes + " |";
  }
  out += '\n';
  for (std::size_t r = 1; r < text.size(); ++r) line(text[r]);
  return out;
}

void Table::write_markdown(const std::filesystem::path& path) const {
  io::write_file_atomic(path, to_markdown());
}

std::string Table::to_html() const {
  std::string out = "<table>\n";
  if (!title_.empty()) out += "<caption>" + html_escape(title_) + "</caption>\n";
  out += "<thead><tr>";
  for (std::size_t c = 0; c < columns_.size(); ++c) {
    out += is_numeric_column(c) ? "<th class=\"num\">" : "<th>";
    out += html_escape(columns_[c].name) + "</th>";
  }
  out += "</tr></thead>\n<tbody>\n";
  for (std::size_t r = 0; r < rows_.size(); ++r) {
    out += "<tr>";
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      const bool number = std::holds_alternative<double>(rows_[r][c]);
      out += number ? "<td class=\"num\">" : "<td>";
      out += html_escape(cell_text(r, c)) + "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  return out;
}

}  // namespace sb::report
