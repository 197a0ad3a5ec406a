// Fuzz target: NumPy arrays (core/io/npy.hpp read_npy), then the typed element access of the
// array read (NpyArray::values / at) for the common dtypes.
#include "core/io/npy.hpp"
#include "fuzz/fuzz_support.hpp"

namespace {

template <class T>
void touch(const sb::io::NpyArray& array) {
  const std::vector<T> values = array.values<T>();
  if (!values.empty()) (void)array.at<T>(values.size() - 1);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = sb::fuzz::input_file(data, size, "array.npy");
  sb::fuzz::expect_input_error(path.filename().string(), [&] {
    const sb::io::NpyArray array = sb::io::read_npy(path);
    if (array.dtype == "<f4") touch<float>(array);
    if (array.dtype == "<f8") touch<double>(array);
    if (array.dtype == "|u1") touch<std::uint8_t>(array);
    if (array.dtype == "<i4") touch<std::int32_t>(array);
    if (array.dtype == "<i8") touch<std::int64_t>(array);
  });
  return 0;
}
