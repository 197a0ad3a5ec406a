// Fuzz target: sonar image-log folders (core/io/sonar_image_log.hpp read_sonar_image_log).
//
// A valid two-frame log is written once (write_sonar_image_log). The first input byte picks the
// file that the rest of the input replaces: 0 frames.csv, 1 sonar.yaml, 2 the first frame's PNG
// (the others keep their valid contents), so one target covers the index, the geometry file and
// the image decoding. Seeds carry the selector byte (fuzz/run.sh prepends it to real images).
#include <map>
#include <string>

#include "core/io/atomic_file.hpp"
#include "core/io/sonar_image_log.hpp"
#include "fuzz/fuzz_support.hpp"
#include "fuzz/sonar_frames.hpp"

namespace {

struct Log {
  std::filesystem::path dir;
  std::map<std::string, std::string> files;  // name -> valid contents
};

const Log& valid_log() {
  static const Log log = [] {
    Log l;
    l.dir = sb::fuzz::scratch_dir() / "fuzzed_image_log";
    sb::io::write_sonar_image_log(l.dir, sb::fuzz::small_sonar_log(2), {true});
    for (const auto& entry : std::filesystem::directory_iterator(l.dir)) {
      l.files[entry.path().filename().string()] = sb::io::read_file(entry.path());
    }
    return l;
  }();
  return log;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Log& log = valid_log();
  static const char* const kTargets[] = {"frames.csv", "sonar.yaml", "frame_000000.png"};
  const std::string target = kTargets[data[0] % 3];
  for (const auto& [name, bytes] : log.files) {
    if (name == target) {
      sb::fuzz::write_bytes(log.dir / name, data + 1, size - 1);
    } else {
      sb::fuzz::write_bytes(log.dir / name, reinterpret_cast<const std::uint8_t*>(bytes.data()),
                            bytes.size());
    }
  }
  // Errors name the file at fault (frames.csv, sonar.yaml, the image) or the folder.
  sb::fuzz::expect_input_error(log.dir.filename().string(),
                               [&] { (void)sb::io::read_sonar_image_log(log.dir); });
  return 0;
}
