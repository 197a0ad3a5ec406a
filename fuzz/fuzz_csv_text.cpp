// Fuzz target: CSV tables and text point clouds (core/io/csv.hpp): every input goes to read_csv
// (comma with header; ';' without header), to CsvTable::number on every field, and to
// read_point_cloud_text.
#include "core/io/csv.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "table.csv");
  const std::string named = path.filename().string();
  for (int variant = 0; variant < 2; ++variant) {
    sb::io::CsvOptions options;
    if (variant == 1) options = {';', false};
    sb::fuzz::expect_input_error(named, [&] {
      const sb::io::CsvTable table = sb::io::read_csv(path, options);
      for (std::size_t r = 0; r < table.row_count(); ++r) {
        for (std::size_t c = 0; c < table.rows[r].size(); ++c) {
          sb::fuzz::expect_input_error(named, [&] { (void)table.number(r, c); });
        }
      }
    });
  }
  sb::fuzz::expect_input_error(named, [&] { (void)sb::io::read_point_cloud_text(path); });
  return 0;
}
