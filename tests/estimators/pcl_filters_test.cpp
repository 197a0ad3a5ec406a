#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/random/stream.hpp"
#include "estimators/lidar/filters.hpp"

namespace sb::est {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// A 4 m x 4 m plane at z = 0 (label 0, 3025 points on a 55 x 55 jittered grid) and uniform outliers
// in the 6 m x 6 m x 4 m box around it (label 1). intensity holds the point's index, so a kept
// point can be traced back to its input.
PointCloud plane_with_outliers(int outliers) {
  RandomStream rng(7);
  PointCloud c;
  for (int i = 0; i < 55; ++i) {
    for (int j = 0; j < 55; ++j) {
      const float x = -2.0f + 4.0f * static_cast<float>(i) / 54.0f;
      const float y = -2.0f + 4.0f * static_cast<float>(j) / 54.0f;
      const auto z = static_cast<float>(rng.uniform(-0.005, 0.005));
      c.push_back({x, y, z}, static_cast<float>(c.size()), 0.001f * static_cast<float>(i),
                  static_cast<std::uint16_t>(j), 0);
    }
  }
  for (int k = 0; k < outliers; ++k) {
    const Eigen::Vector3f p(static_cast<float>(rng.uniform(-3.0, 3.0)),
                            static_cast<float>(rng.uniform(-3.0, 3.0)),
                            static_cast<float>(rng.uniform(-2.0, 2.0)));
    c.push_back(p, static_cast<float>(c.size()), 0.5f, 99, 1);
  }
  return c;
}

void expect_traceable(const PointCloud& out, const PointCloud& in) {
  ASSERT_TRUE(out.consistent());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto k = static_cast<std::size_t>(out.intensity[i]);
    ASSERT_LT(k, in.size());
    EXPECT_EQ(out.xyz[i], in.xyz[k]);
    EXPECT_EQ(out.time_s[i], in.time_s[k]);
    EXPECT_EQ(out.ring[i], in.ring[k]);
    EXPECT_EQ(out.label[i], in.label[k]);
  }
}

TEST(EstimatorsPclFilters, SorRemovesUniformOutliersAndKeepsThePlane) {
  const PointCloud in = plane_with_outliers(300);
  const SorOptions options;  // the seed's mean_k = 500, std_multiplier = 0.25
  ASSERT_EQ(options.mean_k, 500);
  ASSERT_EQ(options.std_multiplier, 0.25);
  const FilterResult r = statistical_outlier_removal(in, options);
  expect_traceable(r.cloud, in);
  std::size_t plane = 0, outliers = 0;
  for (auto l : r.cloud.label) (l == 0 ? plane : outliers)++;
  // Measured: 2673 of 3025 plane points kept (what goes is the rim, whose 500 neighbours lie on
  // one side), 26 of 300 outliers kept, all within 0.53 m of the plane: with k = 500 the
  // neighbourhood spans about 0.7 m, so a point that close looks like part of the surface.
  EXPECT_GE(plane, 2600u);
  EXPECT_LE(outliers, 30u);
  std::size_t inner_plane = 0;
  for (std::size_t i = 0; i < r.cloud.size(); ++i) {
    const Eigen::Vector3f& p = r.cloud.xyz[i];
    if (r.cloud.label[i] == 1) {
      EXPECT_LT(std::abs(p.z()), 0.6f) << "outlier kept at z = " << p.z();
    }
    inner_plane += r.cloud.label[i] == 0 && std::abs(p.x()) < 1.5f && std::abs(p.y()) < 1.5f;
  }
  std::size_t inner_in = 0;
  for (std::size_t i = 0; i < in.size(); ++i) {
    inner_in +=
        in.label[i] == 0 && std::abs(in.xyz[i].x()) < 1.5f && std::abs(in.xyz[i].y()) < 1.5f;
  }
  EXPECT_EQ(inner_plane, inner_in);  // the plane's interior is kept whole
  EXPECT_EQ(r.non_finite_removed, 0u);
  EXPECT_GT(r.time_s, 0.0);
  for (std::size_t i = 1; i < r.cloud.size(); ++i) {
    EXPECT_LT(r.cloud.intensity[i - 1], r.cloud.intensity[i]);  // input order kept
  }
}

TEST(EstimatorsPclFilters, NonFinitePointsAreRemovedBeforePcl) {
  PointCloud in = plane_with_outliers(100);
  const PointCloud clean = in;
  in.push_back({kNan, 0.0f, 0.0f}, -1.0f);
  in.push_back({0.0f, kInf, 0.0f}, -1.0f);
  in.push_back({0.0f, 0.0f, -kInf}, -1.0f);
  // PCL's SOR gives NaN points a mean distance of 0 and keeps them; none may come out.
  const FilterResult sor = statistical_outlier_removal(in, {});
  EXPECT_EQ(sor.non_finite_removed, 3u);
  EXPECT_EQ(sor.cloud.xyz, statistical_outlier_removal(clean, {}).cloud.xyz);
  const FilterResult voxel = voxel_grid(in, {});
  EXPECT_EQ(voxel.non_finite_removed, 3u);
  EXPECT_EQ(voxel.cloud.xyz, voxel_grid(clean, {}).cloud.xyz);
  for (const auto& p : voxel.cloud.xyz) EXPECT_TRUE(p.allFinite());
}

TEST(EstimatorsPclFilters, RemoveNonFiniteKeepsAttributesAligned) {
  PointCloud c;
  c.push_back({1, 2, 3}, 0.1f, 0.01f, 1, 10);
  c.push_back({kNan, 2, 3}, 0.2f, 0.02f, 2, 20);
  c.push_back({4, 5, 6}, 0.3f, 0.03f, 3, 30);
  c.push_back({4, kInf, 6}, 0.4f, 0.04f, 4, 40);
  c.push_back({7, 8, 9}, 0.5f, 0.05f, 5, 50);
  EXPECT_EQ(remove_non_finite(c), 2u);
  ASSERT_EQ(c.size(), 3u);
  ASSERT_TRUE(c.consistent());
  EXPECT_EQ(c.xyz[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_EQ(c.intensity, (std::vector<float>{0.1f, 0.3f, 0.5f}));
  EXPECT_EQ(c.time_s, (std::vector<float>{0.01f, 0.03f, 0.05f}));
  EXPECT_EQ(c.ring, (std::vector<std::uint16_t>{1, 3, 5}));
  EXPECT_EQ(c.label, (std::vector<std::int32_t>{10, 30, 50}));
  EXPECT_EQ(remove_non_finite(c), 0u);
}

// 20 x 20 x 20 points, 5 cm apart, in the cube [0, 1) m offset by half a spacing from the voxel
// walls: 0.2 m voxels hold 4 x 4 x 4 = 64 points each.
PointCloud lattice() {
  PointCloud c;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) {
      for (int k = 0; k < 20; ++k) {
        const Eigen::Vector3f p(0.025f + 0.05f * static_cast<float>(i),
                                0.025f + 0.05f * static_cast<float>(j),
                                0.025f + 0.05f * static_cast<float>(k));
        c.push_back(p, static_cast<float>(c.size()), 0.0f, static_cast<std::uint16_t>(i), k);
      }
    }
  }
  return c;
}

TEST(EstimatorsPclFilters, VoxelGridKeepsOnePointPerVoxel) {
  const PointCloud in = lattice();
  const FilterResult nearest = voxel_grid(in, {});
  ASSERT_EQ(nearest.cloud.size(), 125u);  // 5 x 5 x 5 voxels
  expect_traceable(nearest.cloud, in);
  // Each voxel's centroid is its centre; the nearest of its 64 points is 0.025 m off on each axis.
  for (const auto& p : nearest.cloud.xyz) {
    for (int a = 0; a < 3; ++a) {
      const float centre = 0.1f + 0.2f * std::floor(p[a] / 0.2f);
      EXPECT_NEAR(std::abs(p[a] - centre), 0.025f, 1e-5f);
    }
  }

  VoxelOptions centroid_options;
  centroid_options.representative = VoxelPoint::centroid;
  const FilterResult centroid = voxel_grid(in, centroid_options);
  ASSERT_EQ(centroid.cloud.size(), 125u);
  ASSERT_TRUE(centroid.cloud.consistent());
  for (const auto& p : centroid.cloud.xyz) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p[a], 0.1f + 0.2f * std::floor(p[a] / 0.2f), 1e-5f);
    }
  }

  VoxelOptions coarse;
  coarse.leaf_m = 0.5;
  EXPECT_EQ(voxel_grid(in, coarse).cloud.size(), 8u);
  VoxelOptions fine;
  fine.leaf_m = 0.05;
  EXPECT_EQ(voxel_grid(in, fine).cloud.size(), 8000u);
}

TEST(EstimatorsPclFilters, EmptyCloudGivesEmptyResult) {
  const PointCloud empty;
  EXPECT_TRUE(statistical_outlier_removal(empty, {}).cloud.empty());
  EXPECT_TRUE(voxel_grid(empty, {}).cloud.empty());
  PointCloud all_nan;
  all_nan.push_back({kNan, kNan, kNan});
  const FilterResult r = statistical_outlier_removal(all_nan, {});
  EXPECT_TRUE(r.cloud.empty());
  EXPECT_EQ(r.non_finite_removed, 1u);
}

TEST(EstimatorsPclFilters, BadInputsThrow) {
  const PointCloud in = plane_with_outliers(0);
  SorOptions k0;
  k0.mean_k = 0;
  EXPECT_THROW(statistical_outlier_removal(in, k0), std::invalid_argument);
  SorOptions nan_std;
  nan_std.std_multiplier = std::nan("");
  EXPECT_THROW(statistical_outlier_removal(in, nan_std), std::invalid_argument);
  SorOptions too_many;
  too_many.mean_k = 5000;  // more neighbours than points
  EXPECT_THROW(statistical_outlier_removal(in, too_many), std::invalid_argument);

  for (double leaf : {0.0, -0.1, std::nan(""), HUGE_VAL}) {
    VoxelOptions v;
    v.leaf_m = leaf;
    EXPECT_THROW(voxel_grid(in, v), std::invalid_argument) << leaf;
  }
  PointCloud far;
  far.push_back({3.0e5f, 0.0f, 0.0f});
  VoxelOptions small;
  small.leaf_m = 0.1;  // 3e6 voxels from the origin > 2^20
  try {
    voxel_grid(far, small);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("leaf_m"), std::string::npos) << e.what();
  }

  PointCloud broken = in;
  broken.label.pop_back();
  EXPECT_THROW(statistical_outlier_removal(broken, {}), std::invalid_argument);
  EXPECT_THROW(voxel_grid(broken, {}), std::invalid_argument);
  EXPECT_THROW(remove_non_finite(broken), std::invalid_argument);
}

}  // namespace
}  // namespace sb::est
