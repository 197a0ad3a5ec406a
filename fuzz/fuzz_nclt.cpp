// Fuzz target: NCLT files (core/io/nclt.hpp): every input goes to read_nclt_sync_scan,
// read_nclt_hits and read_nclt_ground_truth.
#include "core/io/nclt.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "nclt.bin");
  const std::string named = path.filename().string();
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_nclt_sync_scan(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_nclt_hits(path); });
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_nclt_ground_truth(path); });
  return 0;
}
