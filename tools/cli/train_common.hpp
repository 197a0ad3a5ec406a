// What the `statebench train` and `predict` commands share: the data hash stored in the weights,
// the checks of the outputs before a run, the per-epoch progress and the printing of scores.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "estimators/learn/fit.hpp"
#include "tools/cli/progress.hpp"

namespace sb::tools {

// SHA-256 of the list of files read ("<path relative to DATA> <SHA-256 of the file>\n" per file,
// sorted), so that weights trained on edited or added logs record another hash. A dataset's
// manifest.json is not used: it describes the files as generated, not as read.
std::string data_hash(const std::filesystem::path& data,
                      const std::vector<std::filesystem::path>& files);

// A score in [0, 1] as "97.33 %"; "n/a" for an undefined one (NaN: a class never predicted or
// never present).
std::string percent(double score);

// Throws UsageError when `file` exists (a link to nothing too) and force is false; `what` names it
// ("--out FILE").
void refuse_overwrite(const std::filesystem::path& file, const std::string& what, bool force);

// Checks before a long run that `dir` is a folder this user can write in, or can be made: the
// nearest part of it that exists is a folder with write permission. Makes nothing. Throws
// UsageError naming `what` ("--out-dir DIR") and the part that is in the way.
void check_output_folder(const std::filesystem::path& dir, const std::string& what);

// Checks before a long run that `file` can be written when the run is done: refuse_overwrite,
// not a folder, and check_output_folder of its folder. Makes nothing.
void check_output_file(const std::filesystem::path& file, const std::string& what, bool force);

// Throws UsageError when `file` is one of `inputs` (the same file, under any path): `what` names
// the output ("--out FILE"), `inputs_what` the inputs ("an arm log"). An output that names a file
// the command reads would replace it, with --force, by what was computed from it.
void refuse_input_as_output(const std::filesystem::path& file, const std::string& what,
                            const std::vector<std::filesystem::path>& inputs,
                            const std::string& inputs_what);

// On a terminal a bar per epoch on stderr; a log line with the losses for every epoch that
// improved, every 10th and the last. `bar` holds the bar between calls.
learn::FitProgressCallback epoch_progress(const std::string& what, std::unique_ptr<Progress>& bar);

}  // namespace sb::tools
