// The statebench command line: parses arguments, dispatches to the subcommands and maps errors to
// exit codes (0 success, 1 a gate failed, 2 bad usage or bad input).
#pragma once

namespace sb::tools {

int run_cli(int argc, char** argv);

}  // namespace sb::tools
