// Fuzz target: soft-arm CSV files: every input goes to read_arm_log (core/io/arm_log.hpp) and
// read_actuator_table (core/io/actuator_table.hpp).
#include "core/io/actuator_table.hpp"
#include "core/io/arm_log.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "arm.csv");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_arm_log(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_actuator_table(path); });
  return 0;
}
