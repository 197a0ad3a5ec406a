// Fuzz target: sonar annotation CSV (core/io/sonar_annotations.hpp read_sonar_annotations),
// checked against a fixed log of three 16-beam x 20-bin frames.
#include "core/io/sonar_annotations.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/sonar_frames.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<sb::SonarFrame> frames = sb::fuzz::small_sonar_log(3);
  const auto path = sb::fuzz::input_file(data, size, "annotations.csv");
  sb::fuzz::expect_input_error(path.filename().string(),
                               [&] { (void)sb::io::read_sonar_annotations(path, frames); });
  return 0;
}
