// A results table, written as CSV (for tools), Markdown (for READMEs) and HTML (for report.html).
//
// Columns are declared first, each with the format of its numeric cells; rows then hold one cell
// per column, text or a number, written by format_number in the column's format.
#pragma once

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "core/report/format.hpp"

namespace sb::report {

// One table cell: text, or a number formatted by its column.
using Cell = std::variant<std::string, double>;

struct Column {
  std::string name;
  NumberFormat format = NumberFormat::kFixed;
  // Digits after the point (kFixed, kScientific) or significant digits (kGeneral), 0 to 17.
  int precision = 3;
};

class Table {
 public:
  // The title is the caption in HTML and a bold line above the Markdown table; CSV has no title.
  explicit Table(std::string title = {});

  // Appends a column. Columns are added before the first row. Throws std::logic_error when rows
  // exist already and std::invalid_argument when precision is outside 0..17.
  Table& add_column(std::string name, NumberFormat format = NumberFormat::kFixed,
                    int precision = 3);
  Table& add_column(Column column);

  // Appends a row of one cell per column, in column order. Throws std::invalid_argument naming the
  // table, the row and both counts when the row has a different number of cells.
  Table& add_row(std::vector<Cell> cells);

  const std::string& title() const { return title_; }
  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<std::vector<Cell>>& rows() const { return rows_; }

  // Text of one cell: the string itself, or the number in its column's format.
  std::string cell_text(std::size_t row, std::size_t column) const;
  // True when the column has at least one row and every cell in it is a number; such columns are
  // right-aligned in Markdown and HTML.
  bool is_numeric_column(std::size_t column) const;

  // RFC 4180 CSV: a header row of column names, then the rows; records end in CRLF. A field is
  // quoted when it holds a comma, a double quote, CR or LF, with inner quotes doubled.
  std::string to_csv() const;
  void write_csv(const std::filesystem::path& path) const;

  // A GitHub-flavoured Markdown pipe table, columns padded to equal width, numeric columns
  // right-aligned ("---:"), text columns left-aligned (":---"). '|' in a cell is written "\|" and
  // a line break "<br>". A non-empty title comes first as "**title**" and a blank line.
  std::string to_markdown() const;
  void write_markdown(const std::filesystem::path& path) const;

  // An HTML <table> fragment with the title as <caption>, the names in <thead> and the rows in
  // <tbody>; all text is escaped, numeric cells have class="num" (HtmlReport right-aligns them).
  std::string to_html() const;

 private:
  std::string title_;
  std::vector<Column> columns_;
  std::vector<std::vector<Cell>> rows_;
};

}  // namespace sb::report
