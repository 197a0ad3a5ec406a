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

// Reads path and its includes. Throws InputError naming the file (and line:column where there is
// one) on: a missing file, or one that cannot be looked up (a name too long, no permission); an
// include naming a folder; a YAML syntax error or an alias expansion past 250,000 values
// (core/scenario/value.hpp); a file that is not a map; a bad or missing `include` entry; an
// include cycle.
Document read_document(const std::filesystem::path& path);

// One `--set KEY=VALUE` on a document's root: KEY is a dotted path through its sections
// ("softarm.arm_seed"; sections it names that are missing are added), VALUE is YAML ("2",
// "[80-65-50]", "{goals: 5}"). A map merges into the section key by key, as an including file's
// keys do; anything else replaces. Values carry the origin "--set KEY", so schema errors and
// relative paths (to the working folder) name it. Throws InputError "--set ASSIGNMENT: ..." on a
// missing '=', a malformed KEY, an empty VALUE, `include`, or a KEY through a non-section.
void apply_override(Value& root, const std::string& assignment);

}  // namespace sb::scenario
