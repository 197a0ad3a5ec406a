#include "tools/run/gates.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "core/scenario/schema.hpp"

namespace sb::tools {

namespace {

std::string num(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6g", x);
  return buf;
}

void collect(const nlohmann::json& j, const std::string& prefix, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      collect(it.value(), prefix.empty() ? it.key() : prefix + "." + it.key(), out);
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      collect(j[i], prefix + "." + std::to_string(i), out);
    }
  } else if (j.is_number() || j.is_null()) {
    out.push_back(prefix);
  }
}

}  // namespace

std::string GateResult::describe() const {
  std::string bounds;
  if (min && max) {
    bounds = "in [" + num(*min) + ", " + num(*max) + "]";
  } else if (min) {
    bounds = ">= " + num(*min);
  } else if (max) {
    bounds = "<= " + num(*max);
  } else {
    bounds = "(no bound)";
  }
  if (!error.empty()) return metric + " = (not a metric of this run) " + bounds;
  return metric + " = " + (defined ? num(value) : std::string("undefined")) + " " + bounds;
}

const nlohmann::json* find_metric(const nlohmann::json& metrics, const std::string& dotted) {
  const nlohmann::json* cur = &metrics;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot - start);
    if (cur->is_object()) {
      auto it = cur->find(part);
      if (it == cur->end()) return nullptr;
      cur = &*it;
    } else if (cur->is_array()) {
      char* end = nullptr;
      const unsigned long i = std::strtoul(part.c_str(), &end, 10);
      if (part.empty() || *end != '\0' || i >= cur->size()) return nullptr;
      cur = &(*cur)[i];
    } else {
      return nullptr;
    }
    if (dot == std::string::npos) return cur;
    start = dot + 1;
  }
}

std::vector<std::string> metric_names(const nlohmann::json& metrics) {
  std::vector<std::string> names;
  collect(metrics, "", names);
  return names;
}

void check_gates(const scenario::Value& gates) {
  for (const scenario::Value& g : gates.items()) {
    const std::string metric = g.at("metric").as_string();
    const scenario::Value* min = g.find("min");
    const scenario::Value* max = g.find("max");
    if (!min && !max) {
      throw InputError::at_line(g.origin().file, g.origin().line, g.origin().column,
                                "gate on '" + metric + "' needs 'min', 'max' or both");
    }
    if (min && max && min->as_double() > max->as_double()) {
      throw InputError::at_line(max->origin().file, max->origin().line, max->origin().column,
                                "gate on '" + metric + "': 'max' " + num(max->as_double()) +
                                    " is below 'min' " + num(min->as_double()) +
                                    ", so it can never pass");
    }
  }
}

std::vector<GateResult> evaluate_gates(const scenario::Value& gates,
                                       const nlohmann::json& metrics) {
  std::vector<GateResult> results;
  for (const scenario::Value& g : gates.items()) {
    GateResult r;
    const scenario::Value& metric = g.at("metric");
    r.metric = metric.as_string();
    if (const auto* v = g.find("min")) r.min = v->as_double();
    if (const auto* v = g.find("max")) r.max = v->as_double();
    const nlohmann::json* value = find_metric(metrics, r.metric);
    if (!value || !(value->is_number() || value->is_null())) {
      std::string msg;
      if (value) {
        const std::string type = value->type_name();
        const bool vowel = type.find_first_of("aeiou") == 0;
        msg = "gate metric '" + r.metric + "' is " + (vowel ? "an " : "a ") + type +
              " in the run's metrics, not a number";
        if (value->is_object() && !value->empty()) {
          msg +=
              "; name one of its members, such as '" + r.metric + "." + value->begin().key() + "'";
        }
      } else {
        msg = "gate metric '" + r.metric + "' is not a metric of this run";
        const std::string near = scenario::nearest(r.metric, metric_names(metrics));
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
      }
      r.error = InputError::at_line(metric.origin().file, metric.origin().line,
                                    metric.origin().column, msg)
                    .what();
      results.push_back(r);
      continue;
    }
    r.defined = value->is_number();
    if (r.defined) {
      r.value = value->get<double>();
      r.passed = (!r.min || r.value >= *r.min) && (!r.max || r.value <= *r.max);
    }
    results.push_back(r);
  }
  return results;
}

}  // namespace sb::tools
