// Helpers for the core/io tests: raw file access, error capture and a deterministic sample cloud.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "core/types/point_cloud.hpp"

namespace sb::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Message of the sb::InputError that f throws; records a test failure when it throws nothing.
inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const sb::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an sb::InputError";
  return {};
}

// True when neither the target nor its AtomicFile partial exists.
inline bool nothing_written(const std::filesystem::path& p) {
  return !std::filesystem::exists(p) && !std::filesystem::exists(p.string() + ".partial");
}

// n points with varied, exactly representable-in-text attributes (a fixed LCG, not <random>).
inline sb::PointCloud sample_cloud(std::size_t n, std::uint32_t seed = 1) {
  sb::PointCloud cloud;
  std::uint32_t s = seed;
  const auto next = [&s]() {
    s = s * 1664525u + 1013904223u;
    return static_cast<float>(s >> 8) / static_cast<float>(1u << 24);  // [0, 1)
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3f p(200.0f * next() - 100.0f, 200.0f * next() - 100.0f,
                            20.0f * next() - 10.0f);
    cloud.push_back(p, next(), 0.1f * next(), static_cast<std::uint16_t>(i % 64),
                    static_cast<std::int32_t>(i % 7) - 1);
  }
  return cloud;
}

inline void expect_clouds_equal(const sb::PointCloud& a, const sb::PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.xyz[i], b.xyz[i]) << "point " << i;
    ASSERT_EQ(a.intensity[i], b.intensity[i]) << "point " << i;
    ASSERT_EQ(a.time_s[i], b.time_s[i]) << "point " << i;
    ASSERT_EQ(a.ring[i], b.ring[i]) << "point " << i;
    ASSERT_EQ(a.label[i], b.label[i]) << "point " << i;
  }
}

}  // namespace sb::test
