// The schema of scenario files: typed keys with units, ranges, choices and defaults.
//
// A Section lists the keys a YAML map may hold. validate() checks a parsed document against it and
// returns the resolved document: every default filled in, every path made absolute. Errors name
// file:line:column and, for an unknown key, the nearest valid one.
//
//   Section s;
//   s.add_int("seed", 0, "root seed of every random stream").range(0, 1e18);
//   s.add_float("max_range_m", 100.0, "farthest return").range(0.1, 1000.0);
//   Section& eval = s.add_section("evaluate", "metrics and gates");
//
// Numeric keys that have a physical unit end in it (`_m`, `_deg`, `_hz`, `_s`, `_pct`, ...):
// add_float checks the suffix against the unit it is given, so a schema cannot forget it.
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario/value.hpp"

namespace sb::scenario {

enum class KeyType {
  Bool,
  Int,
  Float,
  String,
  Path,
  Choice,
  FloatList,
  StringList,
  Vector3,
  Section,
  List
};

class Section;

struct Key {
  std::string name;
  KeyType type = KeyType::String;
  std::string doc;
  std::string unit;       // Float, FloatList, Vector3: the suffix of the name, or ""
  bool required = false;  // no default: the file must give it
  std::optional<Value> default_value;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  std::size_t min_items = 0;  // FloatList, StringList: how many items the list may hold
  std::size_t max_items = std::numeric_limits<std::size_t>::max();
  bool distinct = false;             // StringList: no name may be given twice
  std::vector<std::string> choices;  // Choice
  std::shared_ptr<Section> section;  // Section; List: the schema of each item
  bool optional_section = false;     // Section: absent unless the file gives it

  Key& range(double lo, double hi) {
    min = lo;
    max = hi;
    return *this;
  }
  // FloatList, StringList: the list holds lo..hi items.
  Key& length(std::size_t lo, std::size_t hi = std::numeric_limits<std::size_t>::max()) {
    min_items = lo;
    max_items = hi;
    return *this;
  }
  // StringList: a name given twice is refused at the repeat, with the first place named (a
  // method or configuration would be run twice, its results written over the first's).
  Key& distinct_names() {
    distinct = true;
    return *this;
  }
};

class Section {
 public:
  explicit Section(std::string doc = "") : doc_(std::move(doc)) {}

  Key& add_bool(const std::string& name, bool default_value, const std::string& doc);
  Key& add_int(const std::string& name, std::int64_t default_value, const std::string& doc);
  Key& add_required_int(const std::string& name, const std::string& doc);
  // A number that may be left out: absent from the resolved scenario unless the file gives it.
  Key& add_optional_float(const std::string& name, const std::string& unit, const std::string& doc);
  // `unit` is the suffix the name must end in ("m" for "max_range_m"); "" for a pure number.
  Key& add_float(const std::string& name, double default_value, const std::string& unit,
                 const std::string& doc);
  Key& add_string(const std::string& name, const std::string& default_value,
                  const std::string& doc);
  Key& add_required_string(const std::string& name, const std::string& doc);
  // A file path, resolved relative to the file that names it. Empty default = not given.
  Key& add_path(const std::string& name, const std::string& default_value, const std::string& doc);
  Key& add_required_path(const std::string& name, const std::string& doc);
  Key& add_choice(const std::string& name, const std::vector<std::string>& choices,
                  const std::string& default_value, const std::string& doc);
  Key& add_float_list(const std::string& name, const std::vector<double>& default_value,
                      const std::string& unit, const std::string& doc);
  // A list of names; with `choices`, each must be one of them (an empty choices list allows any).
  Key& add_string_list(const std::string& name, const std::vector<std::string>& default_value,
                       const std::vector<std::string>& choices, const std::string& doc);
  Key& add_vector3(const std::string& name, double x, double y, double z, const std::string& unit,
                   const std::string& doc);
  // A nested map. Present in the resolved scenario with its defaults even when the file omits it,
  // unless optional is set (then it exists only when given).
  Section& add_section(const std::string& name, const std::string& doc, bool optional = false);
  // A list of maps, each checked against the returned section.
  Section& add_list(const std::string& name, const std::string& doc);

  // A section added before, to extend it (a runner adding keys to `evaluate`). Throws
  // std::logic_error when there is no such section.
  Section& subsection(const std::string& name);

  const std::vector<Key>& keys() const { return keys_; }
  const Key* find(const std::string& name) const;
  const std::string& doc() const { return doc_; }

 private:
  Key& add(Key key);
  std::string doc_;
  std::vector<Key> keys_;
};

// Checks `document` against `schema`; returns the resolved document. `context` names the section
// in messages ("top level"). Throws InputError at the first problem.
Value validate(const Value& document, const Section& schema, const std::string& context = "");

// The name in `candidates` closest to `name` (Levenshtein distance), or "" when none is close.
std::string nearest(const std::string& name, const std::vector<std::string>& candidates);

// Human-readable description of a schema, one key a line (`statebench validate --schema`).
std::string describe(const Section& schema, int indent = 0);

}  // namespace sb::scenario
