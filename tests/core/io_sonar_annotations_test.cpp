// Operator annotations as CSV: written and read back with the ping tables giving range and
// bearing, and every bad row rejected with its line.
#include <gtest/gtest.h>

#include <cmath>

#include "core/io/sonar_annotations.hpp"
#include "tests/core/io_test_support.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

// Frames of 8 beams over -0.4..0.4 rad and 10 bins over 1..10 m.
std::vector<SonarFrame> frames(std::size_t n) {
  std::vector<SonarFrame> out(n);
  for (auto& f : out) {
    f.ping.intensity.setZero(10, 8);
    for (int c = 0; c < 8; ++c) f.ping.bearings_rad.push_back(-0.4f + 0.8f * c / 7.0f);
    for (int r = 0; r < 10; ++r) f.ping.ranges_m.push_back(1.0f + r);
  }
  return out;
}

TEST(IoSonarAnnotations, RoundTripReadsRangeAndBearingFromThePing) {
  const auto dir = test::scratch_dir("sonar_annotations");
  std::vector<SonarAnnotation> a(2);
  a[0].frame = 1;
  a[0].duration_s = 2.5;
  a[0].clicks = {{3, 3.5, 4.0, 0.0, 0.0}, {1, 0.0, 9.0, 0.0, 0.0}};
  a[1].frame = 4;
  a[1].duration_s = 2.75;
  a[1].clicks = {{3, 7.0, 0.25, 0.0, 0.0}};
  io::write_sonar_annotations(dir / "clicks.csv", a);
  const auto back = io::read_sonar_annotations(dir / "clicks.csv", frames(5));
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].frame, 1u);
  EXPECT_DOUBLE_EQ(back[0].duration_s, 2.5);
  ASSERT_EQ(back[0].clicks.size(), 2u);
  EXPECT_EQ(back[0].clicks[0].feature, 3);
  // Beam 3.5 is half-way between -0.4 + 0.8 * 3/7 and -0.4 + 0.8 * 4/7: bearing 0.
  EXPECT_NEAR(back[0].clicks[0].bearing_rad, 0.0, 1e-6);
  EXPECT_NEAR(back[0].clicks[0].range_m, 5.0, 1e-6);
  EXPECT_NEAR(back[0].clicks[1].bearing_rad, -0.4, 1e-6);
  EXPECT_NEAR(back[0].clicks[1].range_m, 10.0, 1e-6);
  EXPECT_NEAR(back[1].clicks[0].range_m, 1.25, 1e-6);
  EXPECT_DOUBLE_EQ(back[1].duration_s, 2.75);
}

TEST(IoSonarAnnotations, RejectsBadRowsWithTheirLine) {
  const auto dir = test::scratch_dir("sonar_annotations_bad");
  const auto f = frames(3);
  auto error = [&](const std::string& text) {
    test::spit(dir / "a.csv", text);
    return test::input_error_of([&] { io::read_sonar_annotations(dir / "a.csv", f); });
  };
  const std::string head = "frame,feature,beam,bin\n";
  std::string e = error(head + "0,1,2,3\n1,1,8.2,3\n");
  EXPECT_NE(e.find("a.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside frame 1's image of 8 beams x 10 bins"), std::string::npos) << e;
  e = error(head + "0,1,2,-0.6\n");
  EXPECT_NE(e.find("a.csv:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("outside"), std::string::npos) << e;
  e = error(head + "3,1,2,3\n");
  EXPECT_NE(e.find("frame 3 is not a frame of the log (3 frames"), std::string::npos) << e;
  e = error(head + "0,1,2,3\n0,1,4,5\n");
  EXPECT_NE(e.find("a.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("feature 1 is clicked twice in frame 0"), std::string::npos) << e;
  e = error(head + "0,-2,2,3\n");
  EXPECT_NE(e.find("expected a landmark id"), std::string::npos) << e;
  e = error(head + "0,1,nan,3\n");
  EXPECT_NE(e.find("expected a finite number"), std::string::npos) << e;
  e = error("frame,feature,beam\n0,1,2\n");
  EXPECT_NE(e.find("bin"), std::string::npos) << e;
}

}  // namespace
}  // namespace sb
