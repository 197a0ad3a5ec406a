// Seeded random streams that give the same numbers on every machine and standard library.
//
// One root seed per run; every consumer takes a named sub-stream (`root.substream("lidar/noise")`)
// so that adding a consumer does not shift the numbers of the others. The engine is xoshiro256**
// (Blackman & Vigna), seeded through splitmix64; names are hashed with 64-bit FNV-1a. The
// distributions are written here on purpose: std::normal_distribution and friends are not
// specified bit for bit and differ between standard libraries.
#pragma once

#include <cstdint>
#include <string_view>

namespace sb {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed);

  // Independent stream derived from this stream's seed and a name; does not advance this stream.
  RandomStream substream(std::string_view name) const;

  std::uint64_t seed() const { return seed_; }

  std::uint64_t next_u64();
  // Uniform in [0, 1), 53 random bits.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi);
  // Uniform integer in [0, n), without modulo bias. n must be > 0.
  std::uint64_t uniform_index(std::uint64_t n);
  // Normal with the given mean and standard deviation (Marsaglia polar method: each pair of
  // uniforms gives two values; the second is kept for the next call).
  double normal(double mean = 0.0, double stddev = 1.0);
  // True with probability p.
  bool bernoulli(double p);

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// 64-bit FNV-1a of a string, used to derive sub-stream seeds.
std::uint64_t fnv1a64(std::string_view text);

}  // namespace sb
