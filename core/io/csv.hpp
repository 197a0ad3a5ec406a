// CSV tables (RFC 4180, parsed by libcsv) and point clouds stored as text tables.
//
// Readers throw sb::InputError naming the file, the line and the column (a character column, or a
// field number where stated), the value found and what was expected. Writers go through
// AtomicFile: on any error they throw InputError naming the target and leave no file behind.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/types/point_cloud.hpp"

namespace sb::io {

struct CsvOptions {
  char delimiter = ',';    // field separator; ';' and '\t' are common alternatives
  bool has_header = true;  // the first row names the columns
};

// A CSV file as strings. Fields are unquoted and, outside quotes, trimmed of spaces and tabs.
struct CsvTable {
  std::string source;                          // file it was read from, named in errors
  std::vector<std::string> header;             // column names; empty without has_header
  std::size_t header_line = 0;                 // line of the header row (0 without one; 1 when
                                               // has_header but the file holds no row)
  std::vector<std::vector<std::string>> rows;  // data rows, all as wide as the first row
  std::vector<std::size_t> row_lines;          // line (from 1) where each row starts

  std::size_t row_count() const { return rows.size(); }
  std::size_t column_count() const;

  // Index of the column named name (exact match). Throws InputError naming source and the header
  // line when there is none, or when two columns have that name.
  std::size_t column(std::string_view name) const;

  // Field (row, col) as a double (nan and inf accepted). Throws InputError::at_line(source, line
  // of the row, col + 1, ...) naming the column (by header name when there is one) and the text
  // when it is not a number; here the column of the message is the field number, not a character
  // column. Throws std::out_of_range for a row or column that does not exist.
  double number(std::size_t row, std::size_t col) const;
};

// Reads a CSV file. Lines end in LF, CRLF or a lone CR. Blank lines are skipped; quoted fields may
// hold delimiters, quotes ("") and line breaks (such a row's line is where it starts). A UTF-8
// byte-order mark is ignored; a UTF-16 one is refused (InputError::at_byte 0). Throws
// InputError::at_line on malformed quoting (libcsv strict mode) and on a row with another number
// of fields than the first row (saying so when the first row is one field, as a title line above
// the header or another delimiter leaves it).
CsvTable read_csv(const std::filesystem::path& path, const CsvOptions& options = {});

// Writes header (when not empty) and rows, one row a line ending in '\n'. Fields holding the
// delimiter, a quote, a line break or leading/trailing spaces or tabs are quoted (quotes doubled),
// so read_csv gives back the same strings and write -> read -> write is byte-exact. Throws
// InputError naming the target when a row has no fields or another width than the header.
void write_csv(const std::filesystem::path& path, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows, char delimiter = ',');

// Reads a point cloud stored as a text table, detecting the layout from the first line that is not
// blank or a '#' comment:
//  - comma-separated (the line holds a ','), e.g. libpointmatcher's car_cloud400.csv: parsed as
//    CSV; or
//  - whitespace-separated numbers, e.g. car_cloud401.csv ('#' comment lines skipped).
// In both, a first row whose first field is not a number is a header naming the columns
// (case-insensitive): x, y, z (required, metres), intensity | reflectance | i, time | t |
// timestamp (seconds), ring | laser_id, label; other columns (normals, ...) are ignored. Without
// a header the first three columns are x, y, z and the rest are ignored. Throws InputError::at_line
// naming the line and column (field number in comma mode, character column in whitespace mode) on
// a value that is not a number or does not fit its attribute, and on a row of another width.
PointCloud read_point_cloud_text(const std::filesystem::path& path);

}  // namespace sb::io
