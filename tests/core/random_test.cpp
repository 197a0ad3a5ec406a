#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/random/stream.hpp"

namespace sb {
namespace {

TEST(RandomStream, FixedOutputForAFixedSeed) {
  // xoshiro256** seeded by splitmix64(0): pinned so that a change of engine is caught.
  RandomStream r(0);
  const std::uint64_t first = r.next_u64();
  RandomStream again(0);
  EXPECT_EQ(again.next_u64(), first);
  EXPECT_EQ(first, 0x99ec5f36cb75f2b4ull);
}

TEST(RandomStream, SubstreamsAreIndependentOfConsumption) {
  RandomStream root(1234);
  RandomStream a1 = root.substream("lidar/noise");
  root.next_u64();  // consuming the root does not shift its sub-streams
  RandomStream a2 = root.substream("lidar/noise");
  EXPECT_EQ(a1.next_u64(), a2.next_u64());
  EXPECT_NE(root.substream("lidar/noise").next_u64(), root.substream("lidar/drop").next_u64());
  EXPECT_NE(RandomStream(1).substream("x").next_u64(), RandomStream(2).substream("x").next_u64());
}

TEST(RandomStream, DistributionsHaveTheRightMoments) {
  RandomStream r(7);
  const int n = 200000;
  double sum = 0, sum2 = 0, usum = 0;
  int hits = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(2.0, 3.0);
    sum += x;
    sum2 += x * x;
    const double u = r.uniform(-1.0, 3.0);
    ASSERT_GE(u, -1.0);
    ASSERT_LT(u, 3.0);
    usum += u;
    hits += r.bernoulli(0.25) ? 1 : 0;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Standard errors: 3/sqrt(n) = 0.0067 for the mean; tolerances are about 5 of them.
  EXPECT_NEAR(mean, 2.0, 0.035);
  EXPECT_NEAR(std::sqrt(var), 3.0, 0.03);
  EXPECT_NEAR(usum / n, 1.0, 0.015);
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.25, 0.005);
}

TEST(RandomStream, UniformIndexCoversRangeWithoutBias) {
  RandomStream r(99);
  std::vector<int> counts(6, 0);
  for (int i = 0; i < 60000; ++i) counts[r.uniform_index(6)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);
}

TEST(RandomStream, Fnv1aKnownValues) {
  EXPECT_EQ(fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(fnv1a64("a"), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace sb
