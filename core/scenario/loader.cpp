#include "core/scenario/loader.hpp"

#include <algorithm>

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

}  // namespace sb::scenario
