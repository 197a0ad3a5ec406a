// Reading scenario files: YAML with `include`.
//
// A file may start with `include: other.yaml` or `include: [a.yaml, b.yaml]`; paths are relative to
// the including file. Included files are merged in order, then the including file's own keys
// override them (maps merge key by key; lists and scalars replace). Includes nest; a cycle is an
// error. Every value keeps the file, line and column it came from.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/scenario/value.hpp"

namespace sb::scenario {

struct Document {
  Value root;                                // merged, not yet checked against a schema
  std::vector<std::filesystem::path> files;  // the file and every file it included
};

Document read_document(const std::filesystem::path& path);

}  // namespace sb::scenario
