#include "core/scenario/loader.hpp"

#include <algorithm>
#include <cctype>

#include "core/error.hpp"

namespace sb::scenario {

namespace {

Value read_recursive(const std::filesystem::path& path, std::vector<std::filesystem::path>& stack,
                     std::vector<std::filesystem::path>& files) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(path, ec);
  if (ec) canonical = path.lexically_normal();  // still unique enough to find a cycle
  if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
    std::string chain;
    for (const auto& p : stack) chain += p.filename().string() + " -> ";
    throw InputError::in_file(path.string(),
                              "include cycle: " + chain + canonical.filename().string());
  }
  stack.push_back(canonical);
  files.push_back(path);

  Value doc = load_yaml_file(path);
  if (!doc.is_map()) {
    throw InputError::at_line(path.string(), doc.origin().line, doc.origin().column,
                              "a scenario file must be a map of keys");
  }
  Value merged = Value::map(doc.origin());
  if (const Value* inc = doc.find("include")) {
    std::vector<const Value*> names;
    if (inc->is_scalar()) {
      names.push_back(inc);
    } else if (inc->is_sequence()) {
      for (const auto& item : inc->items()) names.push_back(&item);
    } else {
      throw InputError::at_line(path.string(), inc->origin().line, inc->origin().column,
                                "'include' must be a file name or a list of file names");
    }
    for (const Value* name : names) {
      if (!name->is_scalar() || name->text().empty()) {
        throw InputError::at_line(path.string(), name->origin().line, name->origin().column,
                                  "'include' entries must be file names");
      }
      std::filesystem::path target(name->text());
      if (target.is_relative()) target = path.parent_path() / target;
      std::error_code exists_ec;
      const bool exists = std::filesystem::exists(target, exists_ec);
      if (exists_ec) {  // a name too long, a folder without permission, ...
        throw InputError::at_line(
            path.string(), name->origin().line, name->origin().column,
            "included file '" + name->text() + "' cannot be looked up: " + exists_ec.message());
      }
      if (!exists) {
        throw InputError::at_line(path.string(), name->origin().line, name->origin().column,
                                  "included file '" + name->text() + "' does not exist");
      }
      if (std::filesystem::is_directory(target, exists_ec)) {
        throw InputError::at_line(
            path.string(), name->origin().line, name->origin().column,
            "included file '" + name->text() + "' is a folder; expected a YAML file");
      }
      // A cycle is named at the include entry that closes it.
      std::error_code canonical_ec;
      auto canonical_target = std::filesystem::weakly_canonical(target, canonical_ec);
      if (canonical_ec) canonical_target = target.lexically_normal();
      if (std::find(stack.begin(), stack.end(), canonical_target) != stack.end()) {
        std::string chain;
        for (const auto& p : stack) chain += p.filename().string() + " -> ";
        throw InputError::at_line(path.string(), name->origin().line, name->origin().column,
                                  "include cycle: " + chain + canonical_target.filename().string());
      }
      merged = merge(merged, read_recursive(target, stack, files));
    }
    doc.erase("include");
  }
  stack.pop_back();
  return merge(merged, doc);
}

}  // namespace

Document read_document(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw InputError::in_file(path.string(), ec ? "cannot be looked up: " + ec.message()
                                                : std::string("no such scenario file"));
  }
  Document d;
  std::vector<std::filesystem::path> stack;
  d.root = read_recursive(path, stack, d.files);
  return d;
}

void apply_override(Value& root, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  const auto usage = [&](const std::string& why) {
    return InputError("--set " + assignment + ": " + why);
  };
  if (eq == std::string::npos) throw usage("expected KEY=VALUE, e.g. softarm.arm_seed=2");
  std::vector<std::string> path;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key.find('.', start);
    path.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : path) {
    const bool ok = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!ok) throw usage("KEY must be names joined by '.', e.g. softarm.arm_seed");
  }
  if (path.front() == "include") throw usage("includes are read before --set applies");
  const std::string label = "--set " + key;
  const std::string text = assignment.substr(eq + 1);
  if (std::all_of(text.begin(), text.end(),
                  [](char c) { return std::isspace(static_cast<unsigned char>(c)); })) {
    throw usage("no value after '='");
  }
  // YAML's null (parse_yaml would make it an empty map, as it does an empty file).
  std::string bare = text;
  bare.erase(0, bare.find_first_not_of(" \t"));
  bare.erase(bare.find_last_not_of(" \t") + 1);
  if (bare == "~" || bare == "null" || bare == "Null" || bare == "NULL") {
    throw usage("'" + bare + "' is YAML's null; give the key a value (for an empty text, '\"\"')");
  }
  Value value = parse_yaml(text, label);
  const Origin key_origin{label, 1, 0};
  Value* node = &root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + path[i];
    Value* next = node->find(path[i]);
    if (!next) {
      node->set(path[i], Value::map(key_origin), key_origin);
      next = node->find(path[i]);
    } else if (!next->is_map()) {
      throw usage("'" + walked + "' is not a section (" + next->where() + ")");
    }
    node = next;
  }
  // A map merges into the section key by key, as an including file's keys do.
  Value* existing = node->find(path.back());
  if (existing && existing->is_map() && value.is_map()) {
    *existing = merge(*existing, value);
  } else {
    node->set(path.back(), std::move(value), key_origin);
  }
}

}  // namespace sb::scenario
