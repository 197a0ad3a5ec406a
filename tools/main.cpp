#include "tools/cli/app.hpp"

int main(int argc, char** argv) { return sb::tools::run_cli(argc, argv); }
