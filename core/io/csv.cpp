#include "core/io/csv.hpp"

#include <csv.h>

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

// What libcsv's callbacks fill while one file is parsed line by line.
struct Collector {
  std::vector<std::string> row;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> lines;
  std::size_t row_start_line = 0;
  bool in_row = false;
};

void on_field(void* s, std::size_t len, void* data) {
  auto* c = static_cast<Collector*>(data);
  c->row.emplace_back(s ? static_cast<const char*>(s) : "", s ? len : 0);
}

void on_row(int, void* data) {
  auto* c = static_cast<Collector*>(data);
  c->rows.push_back(std::move(c->row));
  c->row.clear();
  c->lines.push_back(c->row_start_line);
  c->in_row = false;
}

bool blank(std::string_view line) {
  return std::all_of(line.begin(), line.end(),
                     [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n'; });
}

// RAII for the C parser.
class Parser {
 public:
  explicit Parser(char delimiter) {
    if (csv_init(&p_, CSV_STRICT | CSV_STRICT_FINI) != 0) throw std::bad_alloc();
    csv_set_delim(&p_, static_cast<unsigned char>(delimiter));
  }
  ~Parser() { csv_free(&p_); }
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;
  csv_parser* get() { return &p_; }

 private:
  csv_parser p_{};
};

// A UTF-8 byte-order mark is dropped; a UTF-16 one (a spreadsheet's "Unicode text") is refused,
// since every other byte of such a file is a NUL.
std::string_view strip_bom(const std::string& file, std::string_view text) {
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  if (text.size() >= 2 && (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF")) {
    throw InputError::at_byte(file, 0,
                              "UTF-16 text (byte-order mark " + detail::quoted(text.substr(0, 2)) +
                                  "); expected UTF-8 or ASCII text: save the file as UTF-8 CSV");
  }
  return text;
}

// End of the line that starts at pos: after its '\n', its "\r\n" or a lone '\r' (classic Mac
// line ends, which libcsv also takes as row ends), or the end of the text.
std::size_t line_end(std::string_view text, std::size_t pos) {
  const std::size_t brk = text.find_first_of("\r\n", pos);
  if (brk == std::string_view::npos) return text.size();
  if (text[brk] == '\r' && brk + 1 < text.size() && text[brk + 1] == '\n') return brk + 2;
  return brk + 1;
}

// skip_comments: lines starting (outside a quoted field) with '#' are not data.
CsvTable parse_csv_text(const std::string& file, std::string_view text, const CsvOptions& options,
                        bool skip_comments = false) {
  text = strip_bom(file, text);
  Parser parser(options.delimiter);
  Collector c;
  std::size_t pos = 0;
  std::size_t line = 0;
  while (pos < text.size()) {
    ++line;
    const std::size_t end = line_end(text, pos);
    const std::string_view chunk = text.substr(pos, end - pos);
    pos = end;
    if (!c.in_row && skip_comments && detail::blank_or_comment(chunk)) continue;
    if (!c.in_row && !blank(chunk)) {
      c.row_start_line = line;
      c.in_row = true;
    }
    const std::size_t done =
        csv_parse(parser.get(), chunk.data(), chunk.size(), on_field, on_row, &c);
    if (done != chunk.size()) {
      const int err = csv_error(parser.get());
      if (err == CSV_EPARSE) {
        throw InputError::at_line(file, line, done + 1,
                                  "malformed CSV quoting near " +
                                      detail::quoted(chunk.substr(done > 8 ? done - 8 : 0, 16)) +
                                      "; expected quotes only around whole fields, doubled "
                                      "inside them");
      }
      throw InputError::at_line(file, line, 0, std::string("CSV parser: ") + csv_strerror(err));
    }
  }
  if (csv_fini(parser.get(), on_field, on_row, &c) != 0) {
    throw InputError::at_line(file, c.row_start_line, 0,
                              "quoted field opened here is never closed; expected a closing '\"'");
  }

  CsvTable table;
  table.source = file;
  std::size_t first = 0;
  if (options.has_header && !c.rows.empty()) {
    table.header = std::move(c.rows[0]);
    table.header_line = c.lines[0];
    first = 1;
  } else if (options.has_header) {
    table.header_line = 1;  // an empty file: errors about the header name line 1, where it is due
  }
  const std::size_t width =
      options.has_header ? table.header.size() : (c.rows.empty() ? 0 : c.rows[0].size());
  for (std::size_t r = first; r < c.rows.size(); ++r) {
    if (c.rows[r].size() != width) {
      // A first row of one field is most likely no header at all: a title line above it, or
      // fields separated by another delimiter (';' where the decimal point is a comma).
      const std::string hint =
          width == 1 && c.rows[r].size() > 1
              ? "; line " + std::to_string(c.lines[0]) + " is one field, " +
                    detail::quoted(options.has_header ? table.header[0] : c.rows[0][0]) +
                    ": expected " + (options.has_header ? "the header" : "the first row") +
                    " there, its fields separated by '" + options.delimiter +
                    "', and no line above it"
              : "";
      throw InputError::at_line(file, c.lines[r], 0,
                                "expected " + std::to_string(width) + " fields (as in " +
                                    (options.has_header ? "the header" : "the first row") +
                                    ", line " + std::to_string(c.lines[0]) + "), got " +
                                    std::to_string(c.rows[r].size()) + hint);
    }
  }
  table.rows.assign(std::make_move_iterator(c.rows.begin() + static_cast<std::ptrdiff_t>(first)),
                    std::make_move_iterator(c.rows.end()));
  table.row_lines.assign(c.lines.begin() + static_cast<std::ptrdiff_t>(first), c.lines.end());
  return table;
}

bool needs_quotes(const std::string& f, char delimiter) {
  if (f.empty()) return false;
  if (f.front() == ' ' || f.front() == '\t' || f.back() == ' ' || f.back() == '\t') return true;
  return f.find_first_of(std::string{delimiter, '"', '\n', '\r'}) != std::string::npos;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return out;
}

detail::Attribute attribute_from_column(std::string_view name) {
  using detail::Attribute;
  const std::string n = lower(name);
  if (n == "x") return Attribute::x;
  if (n == "y") return Attribute::y;
  if (n == "z") return Attribute::z;
  if (n == "intensity" || n == "reflectance" || n == "i") return Attribute::intensity;
  if (n == "time" || n == "t" || n == "timestamp") return Attribute::time;
  if (n == "ring" || n == "laser_id") return Attribute::ring;
  if (n == "label") return Attribute::label;
  return Attribute::none;
}

// Column -> attribute for a header (first column naming an attribute wins) or, without one, the
// first three columns as x, y, z.
std::vector<detail::Attribute> map_columns(const std::vector<std::string>* header,
                                           std::size_t width, const std::string& file,
                                           std::size_t header_line) {
  using detail::Attribute;
  std::vector<Attribute> map(width, Attribute::none);
  if (!header) {
    if (width < 3) {
      throw InputError::at_line(
          file, header_line, 0,
          "expected at least 3 columns (x y z), got " + std::to_string(width));
    }
    map[0] = Attribute::x;
    map[1] = Attribute::y;
    map[2] = Attribute::z;
    return map;
  }
  bool mapped[8] = {};
  for (std::size_t k = 0; k < width; ++k) {
    Attribute a = attribute_from_column((*header)[k]);
    if (mapped[static_cast<int>(a)]) a = Attribute::none;
    if (a != Attribute::none) mapped[static_cast<int>(a)] = true;
    map[k] = a;
  }
  if (!mapped[static_cast<int>(Attribute::x)] || !mapped[static_cast<int>(Attribute::y)] ||
      !mapped[static_cast<int>(Attribute::z)]) {
    throw InputError::at_line(file, header_line, 0,
                              "header names no x, y and z columns; expected all three");
  }
  return map;
}

PointCloud cloud_from_csv(const std::string& file, std::string_view text) {
  // Header when the first field of the first row is not a number.
  CsvTable table = parse_csv_text(file, text, CsvOptions{',', false}, true);
  PointCloud cloud;
  if (table.rows.empty()) return cloud;
  double unused = 0.0;
  const bool has_header = !detail::parse_double(table.rows[0][0], unused);
  const std::vector<std::string> header = has_header ? table.rows[0] : std::vector<std::string>();
  const std::size_t first = has_header ? 1 : 0;
  const auto map =
      map_columns(has_header ? &header : nullptr, table.column_count(), file, table.row_lines[0]);
  cloud.resize(table.rows.size() - first);
  for (std::size_t r = first; r < table.rows.size(); ++r) {
    for (std::size_t k = 0; k < map.size(); ++k) {
      const std::string& f = table.rows[r][k];
      if (const char* expected = detail::store_attribute_text(cloud, r - first, map[k], f)) {
        throw InputError::at_line(file, table.row_lines[r], k + 1,
                                  std::string("field ") + std::to_string(k + 1) +
                                      (has_header ? " ('" + header[k] + "')" : std::string()) +
                                      ": expected " + expected + ", got " + detail::quoted(f));
      }
    }
  }
  return cloud;
}

PointCloud cloud_from_whitespace(const std::string& file, std::string_view text) {
  PointCloud cloud;
  detail::LineCursor lines(text);
  detail::Line line;
  std::vector<detail::Token> tok;
  std::vector<std::string> header;
  std::vector<detail::Attribute> map;
  std::size_t width = 0, first_line = 0;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    detail::split_whitespace(line.text, tok);
    if (map.empty()) {
      double unused = 0.0;
      const bool has_header = !detail::parse_double(tok[0].text, unused);
      width = tok.size();
      first_line = line.number;
      if (has_header) {
        for (const auto& t : tok) header.emplace_back(t.text);
        map = map_columns(&header, width, file, line.number);
        continue;
      }
      map = map_columns(nullptr, width, file, line.number);
    }
    if (tok.size() != width) {
      throw InputError::at_line(file, line.number, 1,
                                "expected " + std::to_string(width) + " values (as on line " +
                                    std::to_string(first_line) + "), got " +
                                    std::to_string(tok.size()));
    }
    const std::size_t i = cloud.size();
    cloud.push_back(Eigen::Vector3f::Zero());
    for (std::size_t k = 0; k < width; ++k) {
      if (const char* expected = detail::store_attribute_text(cloud, i, map[k], tok[k].text)) {
        const std::string name = header.empty() ? std::string("xyz").substr(k, 1) : header[k];
        throw InputError::at_line(file, line.number, tok[k].column,
                                  std::string("expected ") + expected + " for '" + name +
                                      "', got " + detail::quoted(tok[k].text));
      }
    }
  }
  return cloud;
}

}  // namespace

std::size_t CsvTable::column_count() const {
  return !header.empty() ? header.size() : rows.empty() ? 0 : rows[0].size();
}

std::size_t CsvTable::column(std::string_view name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) {
    std::string names;
    for (const auto& h : header) names += (names.empty() ? "" : ", ") + h;
    throw InputError::at_line(source, header_line, 0,
                              "no column named " + detail::quoted(name) + "; the header has " +
                                  (names.empty() ? std::string("no columns") : names));
  }
  const auto again = std::find(it + 1, header.end(), name);
  if (again != header.end()) {
    throw InputError::at_line(source, header_line, 0,
                              "column " + detail::quoted(name) + " is given twice (fields " +
                                  std::to_string(it - header.begin() + 1) + " and " +
                                  std::to_string(again - header.begin() + 1) +
                                  "); which one is meant is not guessed");
  }
  return static_cast<std::size_t>(it - header.begin());
}

double CsvTable::number(std::size_t row, std::size_t col) const {
  const std::string& f = rows.at(row).at(col);
  double v = 0.0;
  if (!detail::parse_double(f, v)) {
    const std::string name = col < header.size() ? " ('" + header[col] + "')" : std::string();
    throw InputError::at_line(source, row_lines.at(row), col + 1,
                              "field " + std::to_string(col + 1) + name +
                                  ": expected a number, got " + detail::quoted(f));
  }
  return v;
}

CsvTable read_csv(const std::filesystem::path& path, const CsvOptions& options) {
  const std::string file = path.string();
  return parse_csv_text(file, read_file(path), options);
}

void write_csv(const std::filesystem::path& path, const std::vector<std::string>& header,
               const std::vector<std::vector<std::string>>& rows, char delimiter) {
  const std::string file = path.string();
  std::string out;
  const auto append_row = [&](const std::vector<std::string>& row, const std::string& which) {
    if (row.empty()) {
      throw InputError::in_file(file, which + " has no fields; CSV cannot store an empty row");
    }
    if (!header.empty() && row.size() != header.size()) {
      throw InputError::in_file(file, which + " has " + std::to_string(row.size()) +
                                          " fields, expected " + std::to_string(header.size()) +
                                          " (the header)");
    }
    for (std::size_t k = 0; k < row.size(); ++k) {
      if (k > 0) out += delimiter;
      const std::string& f = row[k];
      // A lone empty field would be a blank line, which readers skip: quote it.
      if (needs_quotes(f, delimiter) || (row.size() == 1 && f.empty())) {
        out += '"';
        for (char ch : f) {
          if (ch == '"') out += '"';
          out += ch;
        }
        out += '"';
      } else {
        out += f;
      }
    }
    out += '\n';
  };
  if (!header.empty()) append_row(header, "the header");
  for (std::size_t r = 0; r < rows.size(); ++r) append_row(rows[r], "row " + std::to_string(r));
  write_file_atomic(path, out);
}

PointCloud read_point_cloud_text(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  const std::string_view text = strip_bom(file, bytes);
  detail::LineCursor lines(text);
  detail::Line line;
  while (lines.next(line)) {
    if (detail::blank_or_comment(line.text)) continue;
    if (line.text.find(',') != std::string_view::npos) return cloud_from_csv(file, text);
    break;
  }
  return cloud_from_whitespace(file, text);
}

}  // namespace sb::io
