#include "tools/cli/app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

namespace sb::tools {

int run_cli(int argc, char** argv) {
  CLI::App app{"statebench: simulated sensor worlds and state estimators"};
  app.set_version_flag("--version", std::string("statebench ") + STATEBENCH_VERSION);
  CLI11_PARSE(app, argc, argv);
  return 0;
}

}  // namespace sb::tools
