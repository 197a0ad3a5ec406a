#include "core/scenario/value.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"

namespace sb::scenario {

namespace {

Origin origin_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  if (m.is_null()) return {file, 0, 0};
  return {file, static_cast<std::size_t>(m.line) + 1, static_cast<std::size_t>(m.column) + 1};
}

// Values one document may hold once YAML aliases are expanded. yaml-cpp keeps an alias as a shared
// node, but a Value tree copies it, so a few hundred bytes of aliases repeating aliases ("billion
// laughs") would otherwise expand to billions of values; no scenario comes near this count.
constexpr std::size_t kMaxValues = 250000;
// Levels of nesting one document may hold. An alias inside the node it names ("a: &x [*x]") makes
// a cycle that would otherwise recurse until the stack overflows; no scenario nests past a dozen.
constexpr std::size_t kMaxDepth = 100;

Value convert(const YAML::Node& node, const std::string& file, std::size_t& budget,
              std::size_t depth = 0) {
  const Origin origin = origin_of(node, file);
  if (depth > kMaxDepth) {
    throw InputError::at_line(file, origin.line, origin.column,
                              "values nest deeper than " + std::to_string(kMaxDepth) +
                                  " levels (a YAML alias inside the node it names?)");
  }
  if (budget == 0) {
    throw InputError::at_line(file, origin.line, origin.column,
                              "the document expands to more than " + std::to_string(kMaxValues) +
                                  " values (YAML aliases repeating aliases?); expected at most " +
                                  std::to_string(kMaxValues));
  }
  --budget;
  switch (node.Type()) {
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined: {
      Value v;
      v.set_origin(origin);
      return v;
    }
    case YAML::NodeType::Scalar:
      return Value::scalar(node.Scalar(), origin);
    case YAML::NodeType::Sequence: {
      Value v = Value::sequence(origin);
      for (const auto& item : node) v.push_back(convert(item, file, budget, depth + 1));
      return v;
    }
    case YAML::NodeType::Map: {
      Value v = Value::map(origin);
      for (const auto& kv : node) {
        if (!kv.first.IsScalar()) {
          throw InputError::at_line(file, origin_of(kv.first, file).line,
                                    origin_of(kv.first, file).column, "keys must be plain names");
        }
        const std::string key = kv.first.Scalar();
        if (v.has(key)) {
          const Origin ko = origin_of(kv.first, file);
          throw InputError::at_line(file, ko.line, ko.column, "duplicate key '" + key + "'");
        }
        v.set(key, convert(kv.second, file, budget, depth + 1), origin_of(kv.first, file));
      }
      return v;
    }
  }
  return {};
}

void emit(YAML::Emitter& out, const Value& v) {
  switch (v.kind()) {
    case Value::Kind::Null:
      out << YAML::Null;
      break;
    case Value::Kind::Scalar:
      out << v.text();
      break;
    case Value::Kind::Sequence: {
      const bool flat = std::all_of(v.items().begin(), v.items().end(),
                                    [](const Value& i) { return i.is_scalar(); });
      if (flat) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& item : v.items()) emit(out, item);
      out << YAML::EndSeq;
      break;
    }
    case Value::Kind::Map:
      out << YAML::BeginMap;
      for (std::size_t i = 0; i < v.size(); ++i) {
        out << YAML::Key << v.keys()[i] << YAML::Value;
        emit(out, v.items()[i]);
      }
      out << YAML::EndMap;
      break;
  }
}

}  // namespace

InputError error_at(const Value& v, const std::string& message) {
  return InputError::at_line(v.origin().file, v.origin().line, v.origin().column, message);
}

Value Value::scalar(std::string text, Origin origin) {
  Value v;
  v.kind_ = Kind::Scalar;
  v.text_ = std::move(text);
  v.origin_ = std::move(origin);
  return v;
}

Value Value::map(Origin origin) {
  Value v;
  v.kind_ = Kind::Map;
  v.origin_ = std::move(origin);
  return v;
}

Value Value::sequence(Origin origin) {
  Value v;
  v.kind_ = Kind::Sequence;
  v.origin_ = std::move(origin);
  return v;
}

bool Value::as_bool() const {
  static const char* kTrue[] = {"true", "True", "TRUE", "yes", "on"};
  static const char* kFalse[] = {"false", "False", "FALSE", "no", "off"};
  if (is_scalar()) {
    for (const char* t : kTrue)
      if (text_ == t) return true;
    for (const char* f : kFalse)
      if (text_ == f) return false;
  }
  throw error_at(*this, "expected true or false, got '" + text_ + "'");
}

std::int64_t Value::as_int() const {
  if (is_scalar() && !text_.empty()) {
    errno = 0;
    char* end = nullptr;
    const long long x = std::strtoll(text_.c_str(), &end, 10);
    if (errno == 0 && end && *end == '\0') return x;
  }
  throw error_at(*this, "expected an integer, got '" + text_ + "'");
}

double Value::as_double() const {
  if (is_scalar() && !text_.empty()) {
    errno = 0;
    char* end = nullptr;
    const double x = std::strtod(text_.c_str(), &end);
    if (errno == 0 && end && *end == '\0' && std::isfinite(x)) return x;
  }
  throw error_at(*this, "expected a number, got '" + text_ + "'");
}

std::vector<double> Value::as_doubles() const {
  if (!is_sequence()) throw error_at(*this, "expected a list of numbers");
  std::vector<double> out;
  for (const auto& item : children_) out.push_back(item.as_double());
  return out;
}

Eigen::Vector3d Value::as_vector3() const {
  const auto v = as_doubles();
  if (v.size() != 3) {
    throw error_at(*this, "expected 3 numbers [x, y, z], got " + std::to_string(v.size()));
  }
  return {v[0], v[1], v[2]};
}

const Value* Value::find(const std::string& key) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return &children_[i];
  return nullptr;
}

Value* Value::find(const std::string& key) {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return &children_[i];
  return nullptr;
}

const Value& Value::at(const std::string& key) const {
  const Value* v = find(key);
  if (!v) throw error_at(*this, "missing key '" + key + "'");
  return *v;
}

const Value* Value::find_path(const std::string& dotted) const {
  const Value* cur = this;
  std::size_t start = 0;
  while (cur) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot - start);
    if (!cur->is_map()) return nullptr;
    cur = cur->find(part);
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
  return nullptr;
}

void Value::set(const std::string& key, Value value, Origin key_origin) {
  if (kind_ != Kind::Map) {
    kind_ = Kind::Map;
    children_.clear();
  }
  if (Value* existing = find(key)) {
    *existing = std::move(value);
    return;
  }
  keys_.push_back(key);
  key_origins_.push_back(std::move(key_origin));
  children_.push_back(std::move(value));
}

void Value::erase(const std::string& key) {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) {
      keys_.erase(keys_.begin() + static_cast<std::ptrdiff_t>(i));
      key_origins_.erase(key_origins_.begin() + static_cast<std::ptrdiff_t>(i));
      children_.erase(children_.begin() + static_cast<std::ptrdiff_t>(i));
      return;
    }
  }
}

std::string Value::where() const {
  return origin_.file + ":" + std::to_string(origin_.line) + ":" + std::to_string(origin_.column);
}

namespace {

// Whether a document holds anything but null, and where its first node is.
class ContentProbe : public YAML::EventHandler {
 public:
  bool content = false;
  YAML::Mark mark;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { seen(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    seen(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    seen(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    seen(m);
  }
  void OnMapEnd() override {}

 private:
  void seen(const YAML::Mark& m) {
    if (!content) mark = m;
    content = true;
  }
};

// Empty documents scanned after the first before the rest is left alone.
constexpr int kMaxDocumentsScanned = 64;

}  // namespace

Value parse_yaml(const std::string& text, const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
    // One document a file: a second one ("---") would otherwise be dropped unread. The documents
    // after the first are only scanned, as parser events: yaml-cpp's LoadAll can loop without end
    // on some malformed input.
    std::istringstream in(text);
    YAML::Parser parser(in);
    ContentProbe first;
    if (parser.HandleNextDocument(first)) {
      for (int n = 0; n < kMaxDocumentsScanned; ++n) {
        ContentProbe next;
        if (!parser.HandleNextDocument(next)) break;
        if (!next.content) continue;  // a '---' with nothing after it
        throw InputError::at_line(
            file, next.mark.line >= 0 ? static_cast<std::size_t>(next.mark.line) + 1 : 0,
            next.mark.column >= 0 ? static_cast<std::size_t>(next.mark.column) + 1 : 0,
            "a second YAML document: these files hold one, and a second would go unread "
            "(remove the '---' before it)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(file, static_cast<std::size_t>(e.mark.line) + 1,
                              static_cast<std::size_t>(e.mark.column) + 1, e.msg);
  }
  std::size_t budget = kMaxValues;
  Value v = convert(root, file, budget);
  if (v.is_null()) {
    v = Value::map({file, 1, 1});
  }
  return v;
}

Value load_yaml_file(const std::filesystem::path& path) {
  return parse_yaml(io::read_file(path), path.string());
}

Value merge(const Value& base, const Value& over) {
  if (!base.is_map() || !over.is_map()) return over;
  Value out = base;
  for (std::size_t i = 0; i < over.size(); ++i) {
    const std::string& key = over.keys()[i];
    const Value* existing = out.find(key);
    if (existing) {
      Value merged = merge(*existing, over.items()[i]);
      out.set(key, std::move(merged));
    } else {
      out.set(key, over.items()[i], over.key_origin(i));
    }
  }
  out.set_origin(over.origin());
  return out;
}

std::string to_yaml(const Value& value) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit(out, value);
  return std::string(out.c_str()) + "\n";
}

}  // namespace sb::scenario
