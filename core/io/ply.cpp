#include "core/io/ply.hpp"

#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/parse_util.hpp"

namespace sb::io {

namespace {

using detail::Attribute;
using detail::Line;
using detail::Scalar;
using detail::Token;

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  Attribute attribute = Attribute::none;
  std::size_t offset = 0;  // within a binary vertex record
};

struct Header {
  bool ascii = false;
  bool big_endian = false;
  std::uint64_t vertex_count = 0;
  std::size_t vertex_line = 0;  // header line of "element vertex"
  std::vector<Property> properties;
  std::size_t stride = 0;              // bytes of one binary vertex
  std::size_t data_offset = 0;         // first byte after end_header
  std::size_t last_line = 0;           // line number of end_header
  bool elements_after_vertex = false;  // some element (faces, ...) is declared after the vertices
};

bool scalar_from_name(std::string_view s, Scalar& type) {
  struct Entry {
    const char* name;
    Scalar type;
  };
  static const Entry kTypes[] = {
      {"char", Scalar::i8},     {"int8", Scalar::i8},     {"uchar", Scalar::u8},
      {"uint8", Scalar::u8},    {"short", Scalar::i16},   {"int16", Scalar::i16},
      {"ushort", Scalar::u16},  {"uint16", Scalar::u16},  {"int", Scalar::i32},
      {"int32", Scalar::i32},   {"uint", Scalar::u32},    {"uint32", Scalar::u32},
      {"float", Scalar::f32},   {"float32", Scalar::f32}, {"double", Scalar::f64},
      {"float64", Scalar::f64},
  };
  for (const auto& e : kTypes) {
    if (s == e.name) {
      type = e.type;
      return true;
    }
  }
  return false;
}

// Names are matched ignoring case: CloudCompare writes its scalar fields as scalar_Intensity.
Attribute attribute_from_name(std::string_view name) {
  std::string n(name);
  std::transform(n.begin(), n.end(), n.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (n == "x") return Attribute::x;
  if (n == "y") return Attribute::y;
  if (n == "z") return Attribute::z;
  if (n == "intensity" || n == "reflectance" || n == "scalar_intensity") {
    return Attribute::intensity;
  }
  if (n == "time" || n == "t" || n == "timestamp") return Attribute::time;
  if (n == "ring" || n == "laser_id") return Attribute::ring;
  if (n == "label") return Attribute::label;
  return Attribute::none;
}

Header parse_header(const std::string& file, std::string_view bytes) {
  Header h;
  detail::LineCursor lines(bytes);
  Line line;
  std::vector<Token> tok;
  if (!lines.next(line) || line.text != "ply") {
    throw InputError::at_line(
        file, 1, 1, "expected 'ply' (the PLY magic line), got " + detail::quoted(line.text));
  }
  bool have_format = false;
  int element_index = -1;  // -1: before any element; 0: the vertex element
  bool mapped[8] = {};
  while (true) {
    if (!lines.next(line)) {
      throw InputError::at_line(file, line.number, 0, "header ends without an 'end_header' line");
    }
    detail::split_whitespace(line.text, tok);
    if (tok.empty()) continue;
    const std::string_view key = tok[0].text;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "end_header") {
      if (tok.size() != 1) {
        throw InputError::at_line(
            file, line.number, tok[1].column,
            "expected nothing after 'end_header', got " + detail::quoted(tok[1].text));
      }
      h.data_offset = lines.offset();
      h.last_line = line.number;
      break;
    }
    if (key == "format") {
      if (tok.size() != 3) {
        throw InputError::at_line(
            file, line.number, 1,
            "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0', got " +
                detail::quoted(line.text));
      }
      const std::string_view f = tok[1].text;
      if (f == "ascii") {
        h.ascii = true;
      } else if (f == "binary_little_endian") {
        h.ascii = false;
      } else if (f == "binary_big_endian") {
        h.big_endian = true;
      } else {
        throw InputError::at_line(file, line.number, tok[1].column,
                                  "expected format ascii, binary_little_endian or "
                                  "binary_big_endian, got " +
                                      detail::quoted(f));
      }
      if (tok[2].text != "1.0") {
        throw InputError::at_line(
            file, line.number, tok[2].column,
            "expected format version 1.0, got " + detail::quoted(tok[2].text));
      }
      have_format = true;
      continue;
    }
    if (key == "element") {
      if (tok.size() != 3) {
        throw InputError::at_line(
            file, line.number, 1,
            "expected 'element <name> <count>', got " + detail::quoted(line.text));
      }
      ++element_index;
      if (element_index > 0) h.elements_after_vertex = true;
      if (element_index == 0) {
        if (tok[1].text != "vertex") {
          throw InputError::at_line(
              file, line.number, tok[1].column,
              "expected the vertex element first, got element " + detail::quoted(tok[1].text));
        }
        if (!detail::parse_uint64(tok[2].text, h.vertex_count)) {
          throw InputError::at_line(
              file, line.number, tok[2].column,
              "expected a vertex count (an integer >= 0), got " + detail::quoted(tok[2].text));
        }
        h.vertex_line = line.number;
      }
      continue;
    }
    if (key == "property") {
      if (element_index < 0) {
        throw InputError::at_line(file, line.number, 1,
                                  "expected an 'element' line before the first property");
      }
      if (element_index > 0) continue;  // properties of later elements are not read
      if (tok.size() >= 2 && tok[1].text == "list") {
        throw InputError::at_line(file, line.number, tok[1].column,
                                  "list properties in the vertex element are not supported; "
                                  "expected scalar properties only");
      }
      if (tok.size() != 3) {
        throw InputError::at_line(
            file, line.number, 1,
            "expected 'property <type> <name>', got " + detail::quoted(line.text));
      }
      Property p;
      if (!scalar_from_name(tok[1].text, p.type)) {
        throw InputError::at_line(file, line.number, tok[1].column,
                                  "expected a property type (char uchar short ushort int uint "
                                  "float double, or int8 ... float64), got " +
                                      detail::quoted(tok[1].text));
      }
      p.name = std::string(tok[2].text);
      p.attribute = attribute_from_name(p.name);
      // The first property naming an attribute fills it (e.g. intensity before reflectance).
      if (mapped[static_cast<int>(p.attribute)]) p.attribute = Attribute::none;
      if (p.attribute != Attribute::none) mapped[static_cast<int>(p.attribute)] = true;
      p.offset = h.stride;
      h.stride += detail::scalar_size(p.type);
      h.properties.push_back(std::move(p));
      continue;
    }
    throw InputError::at_line(file, line.number, tok[0].column,
                              "expected a header keyword (format, element, property, comment, "
                              "end_header), got " +
                                  detail::quoted(key));
  }
  if (!have_format) {
    throw InputError::at_line(file, h.last_line, 0, "header has no 'format' line");
  }
  if (element_index < 0) {
    throw InputError::at_line(file, h.last_line, 0, "header has no vertex element");
  }
  if (!mapped[static_cast<int>(Attribute::x)] || !mapped[static_cast<int>(Attribute::y)] ||
      !mapped[static_cast<int>(Attribute::z)]) {
    throw InputError::at_line(file, h.vertex_line, 0,
                              "vertex element lacks an x, y or z property; expected all three");
  }
  return h;
}

void read_binary(const std::string& file, const std::string& bytes, const Header& h,
                 PointCloud& cloud) {
  const std::size_t available = bytes.size() - h.data_offset;
  if (h.vertex_count > available / h.stride) {
    throw InputError::at_byte(
        file, bytes.size(),
        "data ends here, but the header (line " + std::to_string(h.vertex_line) + ") declares " +
            std::to_string(h.vertex_count) + " vertices of " + std::to_string(h.stride) +
            " bytes from byte " + std::to_string(h.data_offset) + "; the file holds " +
            std::to_string(available / h.stride) + " vertices");
  }
  // With no element declared after the vertices, bytes past them belong to nothing the header
  // describes: a vertex count or a property list that is wrong, or two files run together.
  const std::size_t end = h.data_offset + static_cast<std::size_t>(h.vertex_count) * h.stride;
  if (!h.elements_after_vertex && end != bytes.size()) {
    throw InputError::at_byte(
        file, end,
        std::to_string(bytes.size() - end) + " bytes of data after the " +
            std::to_string(h.vertex_count) + " vertices of " + std::to_string(h.stride) +
            " bytes declared in the header (line " + std::to_string(h.vertex_line) +
            "), and the header declares no element after them; expected the file to end here");
  }
  std::vector<detail::RecordField> fields;
  for (const auto& p : h.properties) fields.push_back({&p.name, p.type, p.attribute, p.offset});
  if (h.big_endian) {
    // The same records with each property's bytes reversed: offsets stay where they were.
    std::string swapped = bytes.substr(0, end);
    for (std::size_t i = 0; i < h.vertex_count; ++i) {
      char* record = swapped.data() + h.data_offset + i * h.stride;
      for (const auto& p : h.properties) {
        std::reverse(record + p.offset, record + p.offset + detail::scalar_size(p.type));
      }
    }
    detail::decode_records(file, swapped, h.data_offset, h.stride,
                           static_cast<std::size_t>(h.vertex_count), fields, "vertex", "property",
                           cloud);
    return;
  }
  detail::decode_records(file, bytes, h.data_offset, h.stride,
                         static_cast<std::size_t>(h.vertex_count), fields, "vertex", "property",
                         cloud);
}

void read_ascii(const std::string& file, const std::string& bytes, const Header& h,
                PointCloud& cloud) {
  // Each value takes at least one character and one separator: bound the count before allocating.
  const std::size_t available = bytes.size() - h.data_offset;
  const std::size_t min_bytes = 2 * h.properties.size();
  if (h.vertex_count > (available + 1) / min_bytes) {
    throw InputError::at_byte(file, bytes.size(),
                              "data ends here, but the header (line " +
                                  std::to_string(h.vertex_line) + ") declares " +
                                  std::to_string(h.vertex_count) + " ascii vertices of " +
                                  std::to_string(h.properties.size()) + " values from byte " +
                                  std::to_string(h.data_offset) + "; the file holds at most " +
                                  std::to_string((available + 1) / min_bytes));
  }
  const std::size_t n = static_cast<std::size_t>(h.vertex_count);
  cloud.resize(n);
  detail::LineCursor lines(std::string_view(bytes).substr(h.data_offset), h.last_line + 1);
  Line line;
  line.number = h.last_line;
  std::vector<Token> tok;
  // A time property's values as written, for time_mapping once every vertex is read.
  const Property* time_property = nullptr;
  for (const Property& p : h.properties) {
    if (p.attribute == Attribute::time) time_property = &p;
  }
  std::vector<double> times(time_property != nullptr ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    do {
      if (!lines.next(line)) {
        throw InputError::at_line(file, line.number, 0,
                                  "file ends after " + std::to_string(i) + " of " +
                                      std::to_string(n) + " vertices declared in the header");
      }
      detail::split_whitespace(line.text, tok);
    } while (tok.empty());
    if (tok.size() != h.properties.size()) {
      throw InputError::at_line(file, line.number, 1,
                                "expected " + std::to_string(h.properties.size()) +
                                    " values (one per vertex property), got " +
                                    std::to_string(tok.size()));
    }
    for (std::size_t k = 0; k < tok.size(); ++k) {
      const Property& p = h.properties[k];
      if (p.attribute == Attribute::none) continue;
      if (const char* expected = detail::store_attribute_text(cloud, i, p.attribute, tok[k].text)) {
        throw InputError::at_line(file, line.number, tok[k].column,
                                  std::string("expected ") + expected + " for '" + p.name +
                                      "', got " + detail::quoted(tok[k].text));
      }
      if (&p == time_property) detail::parse_double(tok[k].text, times[i]);
    }
  }
  if (time_property != nullptr) {
    const detail::TimeMapping m =
        detail::time_mapping(detail::integer_scalar(time_property->type), times);
    if (!m.identity()) {
      for (std::size_t i = 0; i < n; ++i) {
        if (const char* expected =
                detail::store_attribute(cloud, i, Attribute::time, m.seconds(times[i]))) {
          throw InputError::in_file(file, "vertex " + std::to_string(i) + " property '" +
                                              time_property->name + "': expected " + expected);
        }
      }
    }
  }
  // As for binary data: with no element after the vertices, a further line is data the header
  // does not describe. Blank lines (a trailing newline or two) carry no data and are allowed.
  if (h.elements_after_vertex) return;
  while (lines.next(line)) {
    detail::split_whitespace(line.text, tok);
    if (tok.empty()) continue;
    throw InputError::at_line(file, line.number, tok[0].column,
                              "a data line after the " + std::to_string(n) +
                                  " vertices declared in the header (line " +
                                  std::to_string(h.vertex_line) +
                                  "), and the header declares no element after them; expected "
                                  "no more data");
  }
}

}  // namespace

void write_ply(const std::filesystem::path& path, const PointCloud& cloud) {
  detail::require_consistent(cloud, path.string());
  std::string out =
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment statebench point cloud; time in seconds from the start of the sweep\n"
      "element vertex " +
      std::to_string(cloud.size()) +
      "\n"
      "property float x\n"
      "property float y\n"
      "property float z\n"
      "property float intensity\n"
      "property float time\n"
      "property ushort ring\n"
      "property int label\n"
      "end_header\n";
  out.reserve(out.size() + cloud.size() * 26);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    detail::append_le(out, cloud.xyz[i].x());
    detail::append_le(out, cloud.xyz[i].y());
    detail::append_le(out, cloud.xyz[i].z());
    detail::append_le(out, cloud.intensity[i]);
    detail::append_le(out, cloud.time_s[i]);
    detail::append_le(out, cloud.ring[i]);
    detail::append_le(out, cloud.label[i]);
  }
  write_file_atomic(path, out);
}

PointCloud read_ply(const std::filesystem::path& path) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  const Header h = parse_header(file, bytes);
  PointCloud cloud;
  if (h.ascii) {
    read_ascii(file, bytes, h, cloud);
  } else {
    read_binary(file, bytes, h, cloud);
  }
  return cloud;
}

}  // namespace sb::io
