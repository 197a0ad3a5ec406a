// core/io/sonar_log: which reader a recorded sonar log goes to, told by its path.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/io/aris.hpp"
#include "core/io/oculus.hpp"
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

}  // namespace
