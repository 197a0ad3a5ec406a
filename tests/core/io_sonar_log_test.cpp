// core/io/sonar_log: which reader a recorded sonar log goes to, told by its path.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/io/aris.hpp"
#include "core/io/oculus.hpp"
#include "core/io/sonar_image_log.hpp"
#include "core/io/sonar_log.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using sb::io::SonarLogFormat;
using sb::test::input_error_of;
using sb::test::slurp;
using sb::test::spit;

TEST(IoSonarLog, AFolderIsAnImageLogAnArisNameInAnyCaseArisAndAnyOtherFileOculus) {
  const fs::path dir = sb::test::scratch_dir("io_sonar_log");
  const fs::path real = sb::test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw";
  // The Oculus ping under names of every kind: only .aris (in any case) is read as ARIS.
  for (const char* name : {"ping", "ping.raw", "ping.bin", "ping.aris.raw"}) {
    spit(dir / name, slurp(real));
    EXPECT_EQ(sb::io::sonar_log_format(dir / name), SonarLogFormat::kOculus) << name;
    const auto pings = sb::io::read_sonar_log(dir / name);
    ASSERT_EQ(pings.size(), 1u) << name;
    EXPECT_EQ(pings[0].intensity, sb::io::read_oculus_file(real)[0].ping.intensity) << name;
  }
  for (const char* name : {"rec.aris", "rec.ARIS", "rec.Aris"}) {
    spit(dir / name, slurp(real));
    EXPECT_EQ(sb::io::sonar_log_format(dir / name), SonarLogFormat::kAris) << name;
    // An Oculus message named .aris goes to the ARIS reader, which names the signature's byte.
    EXPECT_NE(input_error_of([&] {
                sb::io::read_sonar_log(dir / name);
              }).find((dir / name).string() + ": byte 0: "),
              std::string::npos)
        << name;
  }
  fs::create_directories(dir / "log.aris");
  EXPECT_EQ(sb::io::sonar_log_format(dir / "log.aris"), SonarLogFormat::kImageFolder);
  EXPECT_EQ(sb::io::sonar_log_format_name(SonarLogFormat::kImageFolder), "image-folder log");
  EXPECT_NE(input_error_of([&] { sb::io::sonar_log_format(dir / "missing.raw"); })
                .find((dir / "missing.raw").string() + ": no such file or folder; expected a "
                                                       "sonar log"),
            std::string::npos);
}

// As frames, an image log keeps its labels and navigation (convert writes them again); an Oculus
// log's frames have neither.
TEST(IoSonarLog, FramesOfAnImageLogKeepTheirLabelsAndNavigation) {
  const fs::path dir = sb::test::scratch_dir("io_sonar_log_frames");
  std::vector<sb::SonarFrame> frames(2);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    sb::SonarPing& p = frames[k].ping;
    p.stamp_s = 0.5 * static_cast<double>(k);
    p.bearings_rad = {-0.25f, 0.25f};
    p.ranges_m = {1.0f, 2.0f, 3.0f};
    p.intensity = sb::SonarPing::Image::Constant(3, 2, 40.0f * static_cast<float>(k + 1));
    frames[k].has_navigation = true;
    frames[k].nav_pose.translation() = Eigen::Vector3d(1.5 * static_cast<double>(k), 2.0, -3.0);
    frames[k].labelled = true;
    frames[k].informative = k == 1;
  }
  sb::io::write_sonar_image_log(dir / "log", frames);
  const auto back = sb::io::read_sonar_log_frames(dir / "log");
  ASSERT_EQ(back.size(), 2u);
  for (std::size_t k = 0; k < back.size(); ++k) {
    EXPECT_TRUE(back[k].labelled) << k;
    EXPECT_EQ(back[k].informative, k == 1) << k;
    EXPECT_TRUE(back[k].has_navigation) << k;
    EXPECT_EQ(back[k].nav_pose.translation(), frames[k].nav_pose.translation()) << k;
    EXPECT_EQ(back[k].ping.intensity, frames[k].ping.intensity) << k;
  }
  const fs::path real = sb::test::real_data_dir() / "oculus_m1200d" / "one_ping_8bit.raw";
  const auto oculus = sb::io::read_sonar_log_frames(real);
  ASSERT_EQ(oculus.size(), 1u);
  EXPECT_FALSE(oculus[0].labelled);
  EXPECT_FALSE(oculus[0].has_navigation);
  EXPECT_EQ(oculus[0].ping.intensity, sb::io::read_sonar_log(real)[0].intensity);
}

}  // namespace
