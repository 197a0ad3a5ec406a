#include "core/scenario/schema.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "core/error.hpp"

namespace sb::scenario {

namespace {

std::string fmt_number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

InputError error_at(const Origin& o, const std::string& message) {
  return InputError::at_line(o.file, o.line, o.column, message);
}

std::string qualified(const std::string& context, const std::string& name) {
  return context.empty() ? name : context + "." + name;
}

const Origin kDefaultOrigin{"(default)", 0, 0};

Key make_key(const std::string& name, KeyType type, const std::string& doc,
             const std::string& unit = "") {
  Key k;
  k.name = name;
  k.type = type;
  k.doc = doc;
  k.unit = unit;
  return k;
}

Value scalar_default(const std::string& text) { return Value::scalar(text, kDefaultOrigin); }

void check_range(const Key& key, double x, const Value& v, const std::string& name) {
  if (x < key.min || x > key.max) {
    throw error_at(v.origin(), "'" + name + "' = " + v.text() + " is out of range [" +
                                   fmt_number(key.min) + ", " + fmt_number(key.max) + "]");
  }
}

const char* type_name(KeyType t) {
  switch (t) {
    case KeyType::Bool:
      return "true or false";
    case KeyType::Int:
      return "an integer";
    case KeyType::Float:
      return "a number";
    case KeyType::String:
      return "a string";
    case KeyType::Path:
      return "a file path";
    case KeyType::Choice:
      return "one of the listed names";
    case KeyType::FloatList:
      return "a list of numbers";
    case KeyType::StringList:
      return "a list of names";
    case KeyType::Vector3:
      return "a list of 3 numbers";
    case KeyType::Section:
      return "a map of keys";
    case KeyType::List:
      return "a list of maps";
  }
  return "";
}

// A list's item count against the key's length(): "'x' must be a list of 2 numbers, got 1".
void check_length(const Key& key, const Value& v, const std::string& name,
                  const std::string& item) {
  const std::size_t n = v.items().size();
  if (n >= key.min_items && n <= key.max_items) return;
  const auto count = [&item](std::size_t k) {
    return std::to_string(k) + " " + item + (k == 1 ? "" : "s");
  };
  const std::string want = key.min_items == key.max_items ? count(key.min_items)
                           : key.max_items == std::numeric_limits<std::size_t>::max()
                               ? "at least " + count(key.min_items)
                               : std::to_string(key.min_items) + " to " + count(key.max_items);
  throw error_at(v.origin(),
                 "'" + name + "' must be a list of " + want + ", got " + std::to_string(n));
}

Value check_value(const Key& key, const Value& v, const std::string& name) {
  const auto wrong_type = [&](const std::string& got) {
    return error_at(v.origin(), "'" + name + "' must be " + type_name(key.type) + ", got " + got);
  };
  const auto describe_value = [&]() -> std::string {
    if (v.is_scalar()) return "'" + v.text() + "'";
    if (v.is_map()) return "a map";
    if (v.is_sequence()) return "a list";
    return "nothing";
  };
  const bool scalar_type = key.type == KeyType::Bool || key.type == KeyType::Int ||
                           key.type == KeyType::Float || key.type == KeyType::String ||
                           key.type == KeyType::Path || key.type == KeyType::Choice;
  if (scalar_type && !v.is_scalar()) throw wrong_type(describe_value());

  switch (key.type) {
    case KeyType::Bool: {
      bool b;
      try {
        b = v.as_bool();
      } catch (const InputError&) {
        throw wrong_type(describe_value());
      }
      return Value::scalar(b ? "true" : "false", v.origin());
    }
    case KeyType::Int: {
      std::int64_t x;
      try {
        x = v.as_int();
      } catch (const InputError&) {
        throw wrong_type(describe_value());
      }
      check_range(key, static_cast<double>(x), v, name);
      return Value::scalar(std::to_string(x), v.origin());
    }
    case KeyType::Float: {
      double x;
      try {
        x = v.as_double();
      } catch (const InputError&) {
        throw wrong_type(describe_value());
      }
      check_range(key, x, v, name);
      return v;
    }
    case KeyType::String:
      return v;
    case KeyType::Path: {
      if (v.text().empty()) return v;
      std::filesystem::path p(v.text());
      if (p.is_relative() && v.origin().line > 0) {
        p = std::filesystem::path(v.origin().file).parent_path() / p;
      }
      p = std::filesystem::absolute(p).lexically_normal();
      return Value::scalar(p.string(), v.origin());
    }
    case KeyType::Choice: {
      if (std::find(key.choices.begin(), key.choices.end(), v.text()) != key.choices.end()) {
        return v;
      }
      std::string msg =
          "'" + name + "' must be one of " + join(key.choices, ", ") + "; got '" + v.text() + "'";
      const std::string near = nearest(v.text(), key.choices);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      throw error_at(v.origin(), msg);
    }
    case KeyType::FloatList:
    case KeyType::Vector3: {
      if (!v.is_sequence()) throw wrong_type(describe_value());
      check_length(key, v, name, "number");
      if (key.type == KeyType::Vector3 && v.items().size() != 3) {
        throw error_at(v.origin(), "'" + name + "' must be a list of 3 numbers, got " +
                                       std::to_string(v.items().size()));
      }
      for (const auto& item : v.items()) {
        if (!item.is_scalar()) throw wrong_type("a list holding " + std::string("a non-number"));
        double x;
        try {
          x = item.as_double();
        } catch (const InputError&) {
          throw error_at(item.origin(),
                         "'" + name + "' must hold numbers, got '" + item.text() + "'");
        }
        check_range(key, x, item, name);
      }
      return v;
    }
    case KeyType::StringList: {
      if (!v.is_sequence()) throw wrong_type(describe_value());
      check_length(key, v, name, "name");
      for (const auto& item : v.items()) {
        if (!item.is_scalar()) {
          throw error_at(item.origin(), "'" + name + "' must hold names");
        }
        if (!key.choices.empty() &&
            std::find(key.choices.begin(), key.choices.end(), item.text()) == key.choices.end()) {
          std::string msg = "'" + name + "' holds '" + item.text() + "'; each must be one of " +
                            join(key.choices, ", ");
          const std::string near = nearest(item.text(), key.choices);
          if (!near.empty()) msg += " (did you mean '" + near + "'?)";
          throw error_at(item.origin(), msg);
        }
      }
      const auto& items = v.items();
      for (std::size_t i = 0; key.distinct && i < items.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          if (items[j].text() == items[i].text()) {
            throw error_at(items[i].origin(), name + " lists '" + items[i].text() +
                                                  "' twice (first at " + items[j].where() +
                                                  "); name each once");
          }
        }
      }
      return v;
    }
    case KeyType::Section:
      return validate(v, *key.section, name);
    case KeyType::List: {
      if (v.is_null()) return Value::sequence(v.origin());
      if (!v.is_sequence()) throw wrong_type(describe_value());
      Value out = Value::sequence(v.origin());
      for (std::size_t i = 0; i < v.items().size(); ++i) {
        out.push_back(validate(v.items()[i], *key.section, name + "[" + std::to_string(i) + "]"));
      }
      return out;
    }
  }
  return v;
}

std::string default_text(const Key& key) {
  if (!key.default_value) return key.required ? "(required)" : "(optional)";
  const Value& d = *key.default_value;
  if (d.is_scalar()) return d.text().empty() ? "\"\"" : d.text();
  if (d.is_sequence()) {
    std::vector<std::string> parts;
    for (const auto& i : d.items()) parts.push_back(i.text());
    return "[" + join(parts, ", ") + "]";
  }
  return "";
}

}  // namespace

Key& Section::add(Key key) {
  if (find(key.name)) throw std::logic_error("schema: key '" + key.name + "' added twice");
  keys_.push_back(std::move(key));
  return keys_.back();
}

Key& Section::add_bool(const std::string& name, bool default_value, const std::string& doc) {
  Key k = make_key(name, KeyType::Bool, doc);
  k.default_value = scalar_default(default_value ? "true" : "false");
  return add(std::move(k));
}

Key& Section::add_int(const std::string& name, std::int64_t default_value, const std::string& doc) {
  Key k = make_key(name, KeyType::Int, doc);
  k.default_value = scalar_default(std::to_string(default_value));
  return add(std::move(k));
}

Key& Section::add_required_int(const std::string& name, const std::string& doc) {
  Key k = make_key(name, KeyType::Int, doc);
  k.required = true;
  return add(std::move(k));
}

namespace {
void check_unit_suffix(const std::string& name, const std::string& unit) {
  if (unit.empty()) return;
  const std::string suffix = "_" + unit;
  if (name.size() <= suffix.size() ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) {
    throw std::logic_error("schema: key '" + name + "' has unit '" + unit + "' and must end in '" +
                           suffix + "'");
  }
}
}  // namespace

Key& Section::add_float(const std::string& name, double default_value, const std::string& unit,
                        const std::string& doc) {
  check_unit_suffix(name, unit);
  Key k = make_key(name, KeyType::Float, doc, unit);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.15g", default_value);
  k.default_value = scalar_default(buf);
  return add(std::move(k));
}

Key& Section::add_optional_float(const std::string& name, const std::string& unit,
                                 const std::string& doc) {
  check_unit_suffix(name, unit);
  return add(make_key(name, KeyType::Float, doc, unit));
}

Section& Section::subsection(const std::string& name) {
  for (auto& k : keys_) {
    if (k.name == name && k.section && k.type == KeyType::Section) return *k.section;
  }
  throw std::logic_error("schema: no section '" + name + "'");
}

Key& Section::add_string(const std::string& name, const std::string& default_value,
                         const std::string& doc) {
  Key k = make_key(name, KeyType::String, doc);
  k.default_value = scalar_default(default_value);
  return add(std::move(k));
}

Key& Section::add_required_string(const std::string& name, const std::string& doc) {
  Key k = make_key(name, KeyType::String, doc);
  k.required = true;
  return add(std::move(k));
}

Key& Section::add_path(const std::string& name, const std::string& default_value,
                       const std::string& doc) {
  Key k = make_key(name, KeyType::Path, doc);
  k.default_value = scalar_default(default_value);
  return add(std::move(k));
}

Key& Section::add_required_path(const std::string& name, const std::string& doc) {
  Key k = make_key(name, KeyType::Path, doc);
  k.required = true;
  return add(std::move(k));
}

Key& Section::add_choice(const std::string& name, const std::vector<std::string>& choices,
                         const std::string& default_value, const std::string& doc) {
  Key k = make_key(name, KeyType::Choice, doc);
  k.choices = choices;
  if (default_value.empty()) {
    k.required = true;
  } else {
    if (std::find(choices.begin(), choices.end(), default_value) == choices.end()) {
      throw std::logic_error("schema: default of '" + name + "' is not one of its choices");
    }
    k.default_value = scalar_default(default_value);
  }
  return add(std::move(k));
}

Key& Section::add_float_list(const std::string& name, const std::vector<double>& default_value,
                             const std::string& unit, const std::string& doc) {
  check_unit_suffix(name, unit);
  Key k = make_key(name, KeyType::FloatList, doc, unit);
  Value d = Value::sequence(kDefaultOrigin);
  for (double x : default_value) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.15g", x);
    d.push_back(scalar_default(buf));
  }
  k.default_value = d;
  return add(std::move(k));
}

Key& Section::add_string_list(const std::string& name,
                              const std::vector<std::string>& default_value,
                              const std::vector<std::string>& choices, const std::string& doc) {
  Key k = make_key(name, KeyType::StringList, doc);
  k.choices = choices;
  Value d = Value::sequence(kDefaultOrigin);
  for (const auto& x : default_value) d.push_back(scalar_default(x));
  k.default_value = d;
  return add(std::move(k));
}

Key& Section::add_vector3(const std::string& name, double x, double y, double z,
                          const std::string& unit, const std::string& doc) {
  check_unit_suffix(name, unit);
  Key k = make_key(name, KeyType::Vector3, doc, unit);
  Value d = Value::sequence(kDefaultOrigin);
  for (double c : {x, y, z}) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.15g", c);
    d.push_back(scalar_default(buf));
  }
  k.default_value = d;
  return add(std::move(k));
}

Section& Section::add_section(const std::string& name, const std::string& doc, bool optional) {
  Key k = make_key(name, KeyType::Section, doc);
  k.section = std::make_shared<Section>(doc);
  k.optional_section = optional;
  return *add(std::move(k)).section;
}

Section& Section::add_list(const std::string& name, const std::string& doc) {
  Key k = make_key(name, KeyType::List, doc);
  k.section = std::make_shared<Section>(doc);
  return *add(std::move(k)).section;
}

const Key* Section::find(const std::string& name) const {
  for (const auto& k : keys_)
    if (k.name == name) return &k;
  return nullptr;
}

namespace {

// Where a key left out of `document` would go: the map's own place in its file, or the default
// origin for a section that is itself left out everywhere above.
Origin document_origin(const Value& document) {
  return document.origin().file.empty() ? kDefaultOrigin : document.origin();
}

}  // namespace

Value validate(const Value& document, const Section& schema, const std::string& context) {
  const std::string where = context.empty() ? "the top level" : "'" + context + "'";
  if (!document.is_map() && !document.is_null()) {
    throw error_at(document.origin(), where + " must be a map of keys");
  }
  std::vector<std::string> valid;
  for (const auto& k : schema.keys()) valid.push_back(k.name);

  for (std::size_t i = 0; i < document.size(); ++i) {
    const std::string& name = document.keys()[i];
    if (schema.find(name)) continue;
    std::string msg = "unknown key '" + name + "' in " + where;
    const std::string near = nearest(name, valid);
    if (!near.empty()) {
      msg += "; did you mean '" + near + "'?";
    } else {
      msg += "; valid keys: " + join(valid, ", ");
    }
    throw error_at(document.key_origin(i), msg);
  }

  Value out = Value::map(document.origin());
  for (const auto& key : schema.keys()) {
    const std::string name = qualified(context, key.name);
    const Value* given = document.is_map() ? document.find(key.name) : nullptr;
    Origin key_origin = kDefaultOrigin;
    if (given) {
      for (std::size_t i = 0; i < document.size(); ++i)
        if (document.keys()[i] == key.name) key_origin = document.key_origin(i);
    }
    if (given && given->is_null() && key.type != KeyType::Section && key.type != KeyType::List) {
      throw error_at(given->origin(),
                     "'" + name + "' has no value; expected " + type_name(key.type));
    }
    if (given) {
      out.set(key.name, check_value(key, *given, name), key_origin);
    } else if (key.type == KeyType::Section) {
      if (!key.optional_section) {
        out.set(key.name, validate(Value::map(document.origin()), *key.section, name),
                kDefaultOrigin);
      }
    } else if (key.type == KeyType::List) {
      out.set(key.name, Value::sequence(document_origin(document)), kDefaultOrigin);
    } else if (key.required) {
      throw error_at(document.origin(),
                     "missing required key '" + key.name + "' in " + where + " (" + key.doc + ")");
    } else if (key.default_value) {
      // A default that a runner finds unusable is reported where the key would go: at the map
      // that lacks it.
      Value d = *key.default_value;
      d.set_origin(document_origin(document));
      out.set(key.name, std::move(d), kDefaultOrigin);
    }
  }
  return out;
}

std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    // Optimal string alignment distance: Levenshtein plus adjacent transpositions ("sede").
    const std::size_t n = name.size(), m = c.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
      for (std::size_t j = 1; j <= m; ++j) {
        const std::size_t cost = name[i - 1] == c[j - 1] ? 0 : 1;
        d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
        if (i > 1 && j > 1 && name[i - 1] == c[j - 2] && name[i - 2] == c[j - 1]) {
          d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
      }
    }
    const std::size_t dist = d[n][m];
    if (dist < best_d) {
      best_d = dist;
      best = c;
    }
  }
  // Close enough to be a typo: at most a third of the longer name, and at least one edit.
  const std::size_t limit = std::max<std::size_t>(1, std::max(name.size(), best.size()) / 3);
  return best_d <= limit ? best : "";
}

std::string describe(const Section& schema, int indent) {
  std::string out;
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (const auto& k : schema.keys()) {
    out += pad + k.name + ": ";
    switch (k.type) {
      case KeyType::Section:
        out += "# " + k.doc + "\n" + describe(*k.section, indent + 2);
        continue;
      case KeyType::List:
        out += "# list; " + k.doc + "; each item:\n" + describe(*k.section, indent + 4);
        continue;
      case KeyType::Choice:
        out += default_text(k) + "  # one of " + join(k.choices, " | ");
        break;
      default:
        out += default_text(k) + "  # " + type_name(k.type);
        if (k.min != -std::numeric_limits<double>::infinity() ||
            k.max != std::numeric_limits<double>::infinity()) {
          out += " in [" + fmt_number(k.min) + ", " + fmt_number(k.max) + "]";
        }
        break;
    }
    out += "; " + k.doc + "\n";
  }
  return out;
}

}  // namespace sb::scenario
