#include "sim/world/mesh_io.hpp"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace sb::sim {

namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Line number (from 1) of the `ordinal`-th (from 0) face line of an OBJ file, 0 when not found.
std::size_t obj_face_line(const std::filesystem::path& path, std::size_t ordinal) {
  std::ifstream in(path);
  std::string line;
  std::size_t number = 0, faces = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t p = line.find_first_not_of(" \t");
    if (p != std::string::npos && line[p] == 'f' && p + 1 < line.size() &&
        (line[p + 1] == ' ' || line[p + 1] == '\t')) {
      if (faces++ == ordinal) return number;
    }
  }
  return 0;
}

// --- PLY ------------------------------------------------------------------------------------

enum class PlyType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

bool ply_type(const std::string& name, PlyType* t) {
  static const std::pair<const char*, PlyType> kTypes[] = {
      {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
      {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
      {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
      {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
      {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
      {"float64", PlyType::kFloat64}};
  for (const auto& [n, type] : kTypes) {
    if (name == n) {
      *t = type;
      return true;
    }
  }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::kInt8:
    case PlyType::kUint8:
      return 1;
    case PlyType::kInt16:
    case PlyType::kUint16:
      return 2;
    case PlyType::kInt32:
    case PlyType::kUint32:
    case PlyType::kFloat32:
      return 4;
    case PlyType::kFloat64:
      return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::kFloat32;
  bool is_list = false;
  PlyType count_type = PlyType::kUint8;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

// Reads the values of one element instance, ascii (one line of tokens) or binary little-endian.
class PlyCursor {
 public:
  PlyCursor(const std::string& file, const std::string& data, std::size_t offset, bool ascii,
            std::size_t first_line)
      : file_(file), data_(data), pos_(offset), ascii_(ascii), line_(first_line - 1) {}

  // Starts the next element instance (ascii: reads its line); `what` names it in errors.
  void begin(const std::string& what) {
    what_ = what;
    if (!ascii_) return;
    do {
      if (pos_ >= data_.size()) throw error("the file ends before " + what_);
      const std::size_t end = std::min(data_.find('\n', pos_), data_.size());
      tokens_.clear();
      tokens_.str(data_.substr(pos_, end - pos_));
      tokens_.clear();
      pos_ = end + 1;
      ++line_;
    } while (tokens_.str().find_first_not_of(" \t\r") == std::string::npos);
  }

  double read(PlyType type) {
    if (ascii_) {
      std::string token;
      if (!(tokens_ >> token)) throw error("too few values for " + what_);
      char* end = nullptr;
      const double x = std::strtod(token.c_str(), &end);
      if (end == token.c_str() || *end != '\0') {
        throw error("'" + token + "' is not a number (" + what_ + ")");
      }
      return x;
    }
    const std::size_t n = ply_size(type);
    if (pos_ + n > data_.size()) {
      throw error("the file is truncated: " + std::to_string(n) + " more bytes needed for " +
                  what_ + ", the file has " + std::to_string(data_.size()) + " bytes");
    }
    const char* p = data_.data() + pos_;
    pos_ += n;
    switch (type) {
      case PlyType::kInt8:
        return static_cast<std::int8_t>(*p);
      case PlyType::kUint8:
        return static_cast<std::uint8_t>(*p);
      case PlyType::kInt16:
        return load<std::int16_t>(p);
      case PlyType::kUint16:
        return load<std::uint16_t>(p);
      case PlyType::kInt32:
        return load<std::int32_t>(p);
      case PlyType::kUint32:
        return load<std::uint32_t>(p);
      case PlyType::kFloat32:
        return load<float>(p);
      case PlyType::kFloat64:
        return load<double>(p);
    }
    return 0;
  }

  // The place of the value read last: the ascii line or the binary byte offset.
  InputError error(const std::string& message) const {
    if (ascii_) return InputError::at_line(file_, line_, 0, message);
    return InputError::at_byte(file_, pos_, message);
  }
  std::size_t position() const { return ascii_ ? line_ : pos_; }
  InputError error_at(std::size_t position, const std::string& message) const {
    if (ascii_) return InputError::at_line(file_, position, 0, message);
    return InputError::at_byte(file_, position, message);
  }

 private:
  template <typename T>
  static double load(const char* p) {
    T x;
    std::memcpy(&x, p, sizeof(T));  // little-endian host (x86-64, aarch64)
    return static_cast<double>(x);
  }
  const std::string& file_;
  const std::string& data_;
  std::size_t pos_;
  bool ascii_;
  std::size_t line_;
  std::string what_;
  std::istringstream tokens_;
};

}  // namespace

Mesh load_obj(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError::in_file(file, "no such mesh file");
  tinyobj::ObjReaderConfig config;
  config.triangulate = false;  // fans below, so that every face keeps its line
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(file, config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
    // tinyobjloader says "... line N.)"; lift N into the usual file:line form.
    std::size_t line = 0;
    const std::size_t p = err.rfind("line ");
    if (p != std::string::npos) line = std::strtoul(err.c_str() + p + 5, nullptr, 10);
    if (line > 0) throw InputError::at_line(file, line, 0, "malformed OBJ: " + err);
    throw InputError::in_file(file, "malformed OBJ: " + err);
  }
  if (reader.Warning().find("Degenerated face") != std::string::npos) {
    throw InputError::in_file(file, "a face has fewer than three vertices");
  }
  const auto& attrib = reader.GetAttrib();
  Mesh mesh;
  const std::size_t nv = attrib.vertices.size() / 3;
  mesh.vertices.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i) {
    mesh.vertices.emplace_back(attrib.vertices[3 * i], attrib.vertices[3 * i + 1],
                               attrib.vertices[3 * i + 2]);
    if (!mesh.vertices.back().allFinite()) {
      throw InputError::in_file(file, "vertex " + std::to_string(i + 1) + " is not finite");
    }
  }
  std::size_t face_ordinal = 0;
  for (const auto& shape : reader.GetShapes()) {
    std::size_t offset = 0;
    for (const unsigned char fv : shape.mesh.num_face_vertices) {
      const std::size_t n = fv;
      std::vector<int> ids(n);
      for (std::size_t k = 0; k < n; ++k) {
        const int v = shape.mesh.indices[offset + k].vertex_index;
        if (v < 0 || static_cast<std::size_t>(v) >= nv) {
          throw InputError::at_line(file, obj_face_line(path, face_ordinal), 0,
                                    "face names vertex " + std::to_string(v + 1) +
                                        " but the file has vertices 1.." + std::to_string(nv));
        }
        ids[k] = v;
      }
      for (std::size_t k = 1; k + 1 < n; ++k)
        mesh.triangles.emplace_back(ids[0], ids[k], ids[k + 1]);
      offset += n;
      ++face_ordinal;
    }
  }
  return mesh;
}

Mesh load_ply_mesh(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError::in_file(file, "no such mesh file");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  // Header: one keyword line at a time up to end_header.
  std::size_t pos = 0, line_no = 0;
  bool ascii = false, have_format = false;
  std::vector<PlyElement> elements;
  for (;;) {
    if (pos >= data.size()) {
      throw InputError::at_line(file, line_no + 1, 0, "the header has no 'end_header' line");
    }
    const std::size_t end = std::min(data.find('\n', pos), data.size());
    std::string line = data.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = end + 1;
    ++line_no;
    std::istringstream words(line);
    std::string word;
    words >> word;
    const auto fail = [&](const std::string& msg) {
      return InputError::at_line(file, line_no, 0, msg + " (header line '" + line + "')");
    };
    if (line_no == 1) {
      if (word != "ply") throw fail("not a PLY file: the first line must be 'ply'");
      continue;
    }
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "end_header") break;
    if (word == "format") {
      std::string fmt, version;
      words >> fmt >> version;
      if (fmt == "ascii") {
        ascii = true;
      } else if (fmt != "binary_little_endian") {
        throw fail("format '" + fmt + "' is not supported; use ascii or binary_little_endian");
      }
      have_format = true;
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      words >> e.name >> count;
      if (e.name.empty() || count < 0) throw fail("expected 'element NAME COUNT'");
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw fail("a property before any element");
      PlyProperty p;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.is_list = true;
        if (!ply_type(count_type, &p.count_type) || !ply_type(item_type, &p.type)) {
          throw fail("unknown list type");
        }
      } else {
        words >> p.name;
        if (!ply_type(type, &p.type)) throw fail("unknown property type '" + type + "'");
      }
      if (p.name.empty()) throw fail("a property without a name");
      elements.back().properties.push_back(p);
    } else {
      throw fail("unknown header keyword '" + word + "'");
    }
  }
  if (!have_format) throw InputError::at_line(file, line_no, 0, "the header has no format line");

  Mesh mesh;
  bool have_vertices = false;
  PlyCursor cursor(file, data, pos, ascii, line_no + 1);
  for (const auto& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int face_list = -1;
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      const auto& p = e.properties[k];
      for (int a = 0; a < 3; ++a) {
        if (is_vertex && !p.is_list && p.name == std::string(1, static_cast<char>('x' + a))) {
          xyz[a] = static_cast<int>(k);
        }
      }
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        face_list = static_cast<int>(k);
      }
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) {
      throw InputError::in_file(file, "element 'vertex' lacks a property x, y or z");
    }
    if (is_face && face_list < 0) {
      throw InputError::in_file(file, "element 'face' lacks a list 'vertex_indices'");
    }
    if (is_vertex) have_vertices = true;
    for (std::size_t i = 0; i < e.count; ++i) {
      cursor.begin(e.name + " " + std::to_string(i));
      const std::size_t where = cursor.position();
      Eigen::Vector3f v = Eigen::Vector3f::Zero();
      std::vector<int> ids;
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const auto& p = e.properties[k];
        if (!p.is_list) {
          const double x = cursor.read(p.type);
          for (int a = 0; a < 3; ++a) {
            if (static_cast<int>(k) == xyz[a]) v(a) = static_cast<float>(x);
          }
          continue;
        }
        const double n = cursor.read(p.count_type);
        if (!(n >= 0 && n < 1e6) || n != std::floor(n)) throw cursor.error("bad list length");
        for (int j = 0; j < static_cast<int>(n); ++j) {
          const double id = cursor.read(p.type);
          if (static_cast<int>(k) == face_list) ids.push_back(static_cast<int>(id));
        }
      }
      if (is_vertex) {
        if (!v.allFinite())
          throw cursor.error_at(where, "vertex " + std::to_string(i) + " is not finite");
        mesh.vertices.push_back(v);
      }
      if (is_face) {
        if (!have_vertices) throw cursor.error_at(where, "faces before the vertex element");
        if (ids.size() < 3) {
          throw cursor.error_at(where, "face " + std::to_string(i) + " has fewer than 3 vertices");
        }
        for (const int id : ids) {
          if (id < 0 || static_cast<std::size_t>(id) >= mesh.vertices.size()) {
            throw cursor.error_at(where, "face " + std::to_string(i) + " names vertex " +
                                             std::to_string(id) + " but the file has vertices 0.." +
                                             std::to_string(mesh.vertices.size() - 1));
          }
        }
        for (std::size_t j = 1; j + 1 < ids.size(); ++j) {
          mesh.triangles.emplace_back(ids[0], ids[j], ids[j + 1]);
        }
      }
    }
  }
  return mesh;
}

Mesh load_mesh(const std::filesystem::path& path) {
  const std::string ext = lower(path.extension().string());
  if (ext == ".obj") return load_obj(path);
  if (ext == ".ply") return load_ply_mesh(path);
  throw InputError::in_file(path.string(), "unknown mesh format '" + ext + "'; use .obj or .ply");
}

void save_obj(const Mesh& mesh, const std::filesystem::path& path,
              const std::string& header_comment) {
  std::string text;
  char line[128];
  if (!header_comment.empty()) text += "# " + header_comment + "\n";
  for (const auto& v : mesh.vertices) {
    std::snprintf(line, sizeof(line), "v %.9g %.9g %.9g\n", double(v.x()), double(v.y()),
                  double(v.z()));
    text += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof(line), "f %d %d %d\n", t(0) + 1, t(1) + 1, t(2) + 1);
    text += line;
  }
  io::write_file_atomic(path, text);
}

}  // namespace sb::sim
