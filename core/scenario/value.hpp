// A YAML document as statebench sees it: every value remembers the file, line and column it came
// from, so that errors found after `include` merging still name the right place.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace sb::scenario {

struct Origin {
  std::string file;
  std::size_t line = 0;    // from 1; 0 = unknown
  std::size_t column = 0;  // from 1
};

class Value {
 public:
  enum class Kind { Null, Scalar, Map, Sequence };

  Value() = default;
  static Value scalar(std::string text, Origin origin);
  static Value map(Origin origin);
  static Value sequence(Origin origin);

  Kind kind() const { return kind_; }
  bool is_null() const { return kind_ == Kind::Null; }
  bool is_scalar() const { return kind_ == Kind::Scalar; }
  bool is_map() const { return kind_ == Kind::Map; }
  bool is_sequence() const { return kind_ == Kind::Sequence; }
  const Origin& origin() const { return origin_; }
  void set_origin(Origin origin) { origin_ = std::move(origin); }

  // Scalars. The typed accessors throw InputError naming the origin when the text does not parse.
  const std::string& text() const { return text_; }
  bool as_bool() const;
  std::int64_t as_int() const;
  double as_double() const;
  const std::string& as_string() const { return text_; }
  // A sequence of numbers.
  std::vector<double> as_doubles() const;
  Eigen::Vector3d as_vector3() const;

  // Maps, in file order.
  std::size_t size() const { return children_.size(); }
  const std::vector<std::string>& keys() const { return keys_; }
  const Origin& key_origin(std::size_t i) const { return key_origins_[i]; }
  bool has(const std::string& key) const { return find(key) != nullptr; }
  const Value* find(const std::string& key) const;
  Value* find(const std::string& key);
  // Throws InputError naming this map's origin when the key is missing.
  const Value& at(const std::string& key) const;
  // Dotted path through nested maps ("evaluate.rpe_step_frames"); nullptr when absent.
  const Value* find_path(const std::string& dotted) const;
  // Inserts or replaces.
  void set(const std::string& key, Value value, Origin key_origin = {});
  void erase(const std::string& key);

  // Sequences, and the values of maps.
  const std::vector<Value>& items() const { return children_; }
  std::vector<Value>& items() { return children_; }
  void push_back(Value value) { children_.push_back(std::move(value)); }

  // "file:line:column" of this value.
  std::string where() const;

 private:
  Kind kind_ = Kind::Null;
  Origin origin_;
  std::string text_;
  std::vector<std::string> keys_;    // maps only, parallel to children_
  std::vector<Origin> key_origins_;  // maps only
  std::vector<Value> children_;
};

// Parses YAML text; `file` names it in origins and errors. Throws InputError on a syntax error,
// with the line and column yaml-cpp reports, and when aliases expand the document to more than
// 250,000 values (the line and column of the value past the limit).
Value parse_yaml(const std::string& text, const std::string& file);
Value load_yaml_file(const std::filesystem::path& path);

// The InputError for `message` at the value's file, line and column.
InputError error_at(const Value& v, const std::string& message);

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
Value merge(const Value& base, const Value& over);

// Block-style YAML text of a value (the resolved scenario written to run folders).
std::string to_yaml(const Value& value);

}  // namespace sb::scenario
