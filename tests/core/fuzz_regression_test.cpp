// Inputs that once crashed, hung or exhausted a reader (found by the fuzz targets of fuzz/ or while
// writing them; docs/fuzzing.md), kept under tests/data/fuzz/<target>/. Each must now be rejected
// quickly with an sb::InputError whose message names the file and the position at fault.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>

#include "core/io/sonar_annotations.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/scenario/loader.hpp"
#include "core/scenario/schema.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

namespace fs = std::filesystem;

struct Regression {
  const char* target;  // the fuzz target that reads it (fuzz/fuzz_<target>.cpp)
  const char* file;    // under tests/data/fuzz/<target>/
  const char* where;   // expected in the message after the path the reader names
  std::function<void(const fs::path&)> read;  // reads the input as its fuzz target does
  // The path the error must name: the input itself, or the file at fault in a folder it fills.
  std::function<fs::path(const fs::path&)> named = [](const fs::path& p) { return p; };
};

// As fuzz/fuzz_sonar_image_log.cpp: a valid two-frame log whose file picked by the first input
// byte (0 frames.csv, 1 sonar.yaml, 2 the first frame) holds the rest of the input.
const fs::path& image_log_dir() {
  static const fs::path dir = sb::test::scratch_dir("fuzz_regression_log");
  return dir;
}

// n frames of 16 beams x 20 range bins, as fuzz/sonar_frames.hpp makes them for the sonar targets.
std::vector<sb::SonarFrame> small_frames(std::size_t n) {
  std::vector<sb::SonarFrame> frames(n);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    sb::SonarPing& p = frames[k].ping;
    p.stamp_s = 0.1 * static_cast<double>(k);
    p.intensity.setConstant(20, 16, 40.0f);
    for (int c = 0; c < 16; ++c) p.bearings_rad.push_back(static_cast<float>((c - 7.5) * 0.13));
    for (int r = 0; r < 20; ++r) p.ranges_m.push_back(static_cast<float>(0.25 + 0.5 * r));
  }
  return frames;
}

void read_as_image_log(const fs::path& input) {
  const std::vector<sb::SonarFrame> frames = small_frames(2);
  const fs::path& dir = image_log_dir();
  sb::io::write_sonar_image_log(dir, frames, {true});
  const std::string bytes = sb::test::slurp(input);
  static const char* const kTargets[] = {"frames.csv", "sonar.yaml", "frame_000000.png"};
  sb::test::spit(dir / kTargets[static_cast<unsigned char>(bytes.at(0)) % 3], bytes.substr(1));
  (void)sb::io::read_sonar_image_log(dir);
}

fs::path image_log_index(const fs::path&) { return image_log_dir() / "frames.csv"; }

const std::vector<Regression>& regressions() {
  static const std::vector<Regression> list = {
      // 522 bytes of YAML aliases that repeat aliases eight levels deep: expanding them took
      // minutes and more than 7 GB before the value budget of core/scenario/value.cpp.
      {"fuzz_scenario", "alias-bomb.yaml", ":2:28: the document expands to more than 250000 values",
       [](const fs::path& p) { (void)sb::scenario::read_document(p); }},
      // A feature id of 5.6e21 (an integer as a double): converting it to int was undefined
      // behaviour (UBSan, found by fuzz_sonar_annotations in its 120 s run).
      {"fuzz_sonar_annotations", "crash-ea988fd8c6b3b8b660f775003ff200e566ca47f8",
       ":2:2: feature 5555555555555555555555.5; expected a landmark id, an integer in "
       "0..2147483647",
       [](const fs::path& p) { (void)sb::io::read_sonar_annotations(p, small_frames(3)); }},
      // An `include:` whose file name is longer than NAME_MAX: std::filesystem::exists threw
      // filesystem_error ("File name too long"), reported by the CLI as an internal error (found by
      // fuzz_scenario in its 180 s run).
      {"fuzz_scenario", "crash-f44e63a09b8e4e8a7ece1c948c27aae334d3c79f", ":3:5: included file '",
       [](const fs::path& p) { (void)sb::scenario::read_document(p); }},
      // `include: ../`: the error named the folder, not the scenario file and the line of the
      // include (found by fuzz_scenario in its last 60 s run).
      {"fuzz_scenario", "crash-b84c0aa0389a24b8df48d6be28b7e522a8b87a37",
       ":4:10: included file '../' is a folder; expected a YAML file",
       [](const fs::path& p) { (void)sb::scenario::read_document(p); }},
      // 701 bytes of a scenario mutated into many YAML documents: yaml-cpp's LoadAll, which the
      // loader had just begun to use to refuse a second document, never returned (a libFuzzer
      // timeout in CI). Documents after the first are now only scanned as parser events. Read as
      // fuzz/fuzz_scenario.cpp does: its schema requires a name, and the first document is empty.
      {"fuzz_scenario", "timeout-483585f60f9975e8595a2987a0eb4062dedda9ba",
       ":1:1: missing required key 'name'",
       [](const fs::path& p) {
         sb::scenario::Section schema("fuzzed scenario");
         schema.add_required_string("name", "name");
         (void)sb::scenario::validate(sb::scenario::read_document(p).root, schema);
       }},
      // An alias inside the node its anchor names: a cycle that the value conversion followed
      // until the stack overflowed (found by fuzz_scenario in a 180 s run).
      {"fuzz_scenario", "crash-989748629de058c25dd81aaaadb97b859389cefa",
       ":2:15: values nest deeper than 100 levels",
       [](const fs::path& p) { (void)sb::scenario::read_document(p); }},
      // 95 bytes of PNG whose header declares 17000 x 17000 RGBA pixels of 16 bits: OpenCV
      // allocated 2.3 GB before finding the data missing.
      {"fuzz_sonar_image_log", "oom-png-17000x17000-rgba16",
       ":2: image 'frame_000000.png': byte 16: the PNG header declares 17000 x 17000 pixels",
       read_as_image_log, image_log_index},
      // 166 bytes of JPEG declaring 40000 x 40000 pixels: OpenCV threw cv::Exception
      // (CV_IO_MAX_IMAGE_PIXELS), which the CLI reported as an internal error (exit 3).
      {"fuzz_sonar_image_log", "crash-jpeg-40000x40000",
       ":2: image 'frame_000000.png': byte 76: the JPEG header declares 40000 x 40000 pixels",
       read_as_image_log, image_log_index},
      // 133 bytes that are no PNG but hold DICOM's "DICM" at byte 128: cv::imdecode handed them
      // to GDCM, whose reader aborted the program on a failed assert() (found by
      // fuzz_sonar_image_log in a CI run). Only PNG and JPEG signatures reach OpenCV now.
      {"fuzz_sonar_image_log", "crash-02e9a4af61a9f11b169008eb5199db811f4f0c1c",
       ":2: image 'frame_000000.png' cannot be decoded: byte 0 starts neither PNG's signature",
       read_as_image_log, image_log_index},
      // The same bytes behind a PNG signature: OpenCV's PNG decoder takes them (it is tried
      // before GDCM's) and fails cleanly.
      {"fuzz_sonar_image_log", "png-signature-then-dicm",
       ":2: image 'frame_000000.png' cannot be decoded; expected a PNG or JPEG file",
       read_as_image_log, image_log_index},
  };
  return list;
}

TEST(FuzzRegression, EveryInputIsRejectedQuicklyWithItsPosition) {
  for (const auto& r : regressions()) {
    const fs::path path = sb::test::source_dir() / "tests" / "data" / "fuzz" / r.target / r.file;
    ASSERT_TRUE(fs::exists(path)) << path;
    const auto start = std::chrono::steady_clock::now();
    const std::string msg = sb::test::input_error_of([&] { r.read(path); });
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(msg.find(r.named(path).string() + r.where), std::string::npos)
        << r.file << ": expected '" << r.where << "' in: " << msg;
    EXPECT_LT(seconds, 10.0) << r.file;  // well under 1 s here; minutes before the fix
  }
}

// Every file kept under tests/data/fuzz/ is listed above (a new crash input needs its row).
TEST(FuzzRegression, EveryKeptInputHasARow) {
  const fs::path root = sb::test::source_dir() / "tests" / "data" / "fuzz";
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    ++files;
    const std::string target = entry.path().parent_path().filename().string();
    const std::string name = entry.path().filename().string();
    bool listed = false;
    for (const auto& r : regressions()) listed = listed || (target == r.target && name == r.file);
    EXPECT_TRUE(listed) << entry.path() << " has no row in fuzz_regression_test.cpp";
  }
  EXPECT_EQ(files, regressions().size());
}

}  // namespace
