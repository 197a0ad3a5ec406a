// The DAE filter: projection, network, mask, re-projection; and its weights file header.
#include "estimators/lidar/dae.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/error.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae_internal.hpp"
#include "estimators/lidar/dae_network.hpp"

namespace sb::est {

namespace {

std::string describe(const ProjectionParams& p) {
  char text[160];
  std::snprintf(text, sizeof text, "%dx%d (range %g m, cell %g m, z range %g m)", p.size(),
                p.size(), p.range_m, p.cell_m, p.z_range_m);
  return text;
}

bool same(const ProjectionParams& a, const ProjectionParams& b) {
  auto eq = [](double x, double y) { return std::abs(x - y) <= 1e-9 * std::max(1.0, std::abs(x)); };
  return eq(a.range_m, b.range_m) && eq(a.cell_m, b.cell_m) && eq(a.z_range_m, b.z_range_m);
}

}  // namespace

double DaeMaskQuality::recall() const {
  return clean_pixels == 0 ? 1.0 : static_cast<double>(clean_kept) / clean_pixels;
}
double DaeMaskQuality::precision() const {
  const std::size_t kept = clean_kept + noise_kept;
  return kept == 0 ? 1.0 : static_cast<double>(clean_kept) / kept;
}
double DaeMaskQuality::noise_removed() const {
  return noise_pixels == 0 ? 1.0 : 1.0 - static_cast<double>(noise_kept) / noise_pixels;
}

DaeMaskQuality dae_mask_quality(const std::vector<std::uint8_t>& keep,
                                const TopDownProjection& noisy, const TopDownProjection& clean) {
  if (keep.size() != noisy.count.size() || clean.count.size() != noisy.count.size()) {
    throw std::invalid_argument("dae_mask_quality: mask, noisy and clean sizes differ");
  }
  DaeMaskQuality q;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    if (noisy.count[i] == 0) continue;
    const bool is_clean = clean.count[i] > 0;
    (is_clean ? q.clean_pixels : q.noise_pixels) += 1;
    if (keep[i]) (is_clean ? q.clean_kept : q.noise_kept) += 1;
  }
  return q;
}

void dae_input_planes(const TopDownProjection& projection, float* out) {
  const std::size_t n = projection.height.size();
  for (std::size_t i = 0; i < n; ++i) {
    // A non-finite height (a NaN point projected by the caller) would spread through every
    // convolution: such a pixel is treated as empty.
    const bool ok = projection.count[i] > 0 && std::isfinite(projection.height[i]);
    out[i] = ok ? projection.height[i] : 0.0f;
    out[n + i] = ok ? 1.0f : 0.0f;
  }
}

DaePrecision parse_dae_precision(const std::string& name) {
  if (name == "float32") return DaePrecision::float32;
  if (name == "bfloat16") return DaePrecision::bfloat16;
  throw std::invalid_argument("DAE precision '" + name + "' is neither float32 nor bfloat16");
}

DaeArchitecture DaeArchitecture::named(const std::string& name) {
  if (name == "seed") return seed();
  if (name == "light") return light();
  if (name == "fast") return fast();
  throw std::invalid_argument("DAE network '" + name + "' is none of seed, light, fast");
}

void check_architecture(const DaeArchitecture& a, const ProjectionParams& p,
                        const std::string& where) {
  const int size = p.size();
  const int divisor = 4 * a.stem_stride;
  std::string problem;
  if (a.width < 1 || a.width > 256)
    problem = "width " + std::to_string(a.width) + " not in [1, 256]";
  else if (a.stem_stride != 1 && a.stem_stride != 2)
    problem = "stem stride " + std::to_string(a.stem_stride) + " is neither 1 nor 2";
  else if (a.block < 1 || a.block > 16)
    problem = "block " + std::to_string(a.block) + " not in [1, 16]";
  else if (a.block > 1 && a.stem_stride != 1)
    problem = "block " + std::to_string(a.block) + " needs stem stride 1";
  else if (a.block > 1 && (size % a.block != 0 || size / a.block < 8))
    problem = "projection size " + std::to_string(size) + " is not a multiple of the block " +
              std::to_string(a.block) + " with at least 8 blocks a side";
  else if (!(a.dropout >= 0 && a.dropout < 1))
    problem = "dropout not in [0, 1)";
  else if (!(a.l2 >= 0))
    problem = "L2 factor is negative";
  else if (a.block == 1 && (size < divisor || size % divisor != 0))
    problem = "projection size " + std::to_string(size) + " is not a multiple of " +
              std::to_string(divisor) + " (4 x stem stride)";
  if (!problem.empty()) throw InputError(where + ": DAE " + problem);
}

std::string dae_number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::map<std::string, std::string> dae_checkpoint_meta(const DaeArchitecture& a,
                                                       const ProjectionParams& p, double threshold,
                                                       const std::string& data_manifest_hash) {
  std::map<std::string, std::string> m;
  m["format"] = kDaeFormat;
  m["arch.width"] = std::to_string(a.width);
  m["arch.stem_stride"] = std::to_string(a.stem_stride);
  m["arch.block"] = std::to_string(a.block);
  m["arch.dropout"] = dae_number(a.dropout);
  m["arch.l2"] = dae_number(a.l2);
  m["projection.range_m"] = dae_number(p.range_m);
  m["projection.cell_m"] = dae_number(p.cell_m);
  m["projection.z_range_m"] = dae_number(p.z_range_m);
  m["projection.size"] = std::to_string(p.size());
  m["threshold"] = dae_number(threshold);
  m["data.manifest_hash"] = data_manifest_hash;
  return m;
}

DaeFilter::DaeFilter() = default;
DaeFilter::DaeFilter(DaeFilter&&) noexcept = default;
DaeFilter& DaeFilter::operator=(DaeFilter&&) noexcept = default;
DaeFilter::~DaeFilter() = default;

DaeFilter DaeFilter::untrained(const DaeArchitecture& architecture,
                               const ProjectionParams& projection, std::uint64_t seed) {
  check_architecture(architecture, projection, "untrained DAE");
  learn::keep_tensor_memory();
  learn::seed_torch(seed);
  DaeFilter f;
  f.architecture_ = architecture;
  f.projection_ = projection;
  f.net_ = std::make_unique<DaeNetwork>(architecture);
  return f;
}

DaeFilter DaeFilter::load(const std::string& path) {
  learn::keep_tensor_memory();
  const learn::Checkpoint ck = learn::read_checkpoint(path, kDaeFormat, "DAE");
  DaeFilter f;
  f.source_ = path;
  f.architecture_.width = static_cast<int>(ck.number("arch.width"));
  f.architecture_.stem_stride = static_cast<int>(ck.number("arch.stem_stride"));
  f.architecture_.dropout = ck.number("arch.dropout");
  f.architecture_.l2 = ck.number("arch.l2");
  // Files written before the block option have none: their networks are unfolded (block 1).
  f.architecture_.block =
      ck.meta.count("arch.block") ? static_cast<int>(ck.number("arch.block")) : 1;
  f.projection_.range_m = ck.number("projection.range_m");
  f.projection_.cell_m = ck.number("projection.cell_m");
  f.projection_.z_range_m = ck.number("projection.z_range_m");
  if (!(f.projection_.range_m > 0 && f.projection_.cell_m > 0 && f.projection_.z_range_m > 0)) {
    throw InputError::in_file(path, "projection range, cell and z range must be positive");
  }
  check_architecture(f.architecture_, f.projection_, path);
  f.threshold_ = ck.number("threshold");
  if (!(f.threshold_ > 0 && f.threshold_ < 1)) {
    throw InputError::in_file(path, "threshold " + ck.get("threshold") + " not in (0, 1)");
  }
  const auto hash = ck.meta.find("data.manifest_hash");
  if (hash != ck.meta.end()) f.data_hash_ = hash->second;
  f.net_ = std::make_unique<DaeNetwork>(f.architecture_);
  try {
    f.net_->load(ck.tensors);
  } catch (const std::runtime_error& e) {
    throw InputError::in_file(path, "tensors do not fit the network of width " +
                                        ck.get("arch.width") +
                                        " its header describes: " + e.what());
  }
  return f;
}

void DaeFilter::set_device(learn::Device device) {
  try {
    net_->to_device(device);
  } catch (const std::runtime_error& e) {
    throw InputError((source_.empty() ? std::string("untrained DAE") : source_) + ": " + e.what());
  }
}

void DaeFilter::set_precision(DaePrecision precision) {
  net_->set_inference_bfloat16(precision == DaePrecision::bfloat16);
  precision_ = precision;
}

void DaeFilter::set_voxel_cells(int cells) {
  if (cells < 1 || cells > 8) {
    throw std::invalid_argument("DAE voxel_cells " + std::to_string(cells) + " not in [1, 8]");
  }
  voxel_cells_ = cells;
}

DaeFilter DaeFilter::load(const std::string& path, const ProjectionParams& expected) {
  DaeFilter f = load(path);
  if (!same(f.projection_, expected)) {
    throw InputError::in_file(path, "weights made for a " + describe(f.projection_) +
                                        " projection, asked for " + describe(expected) +
                                        "; retrain for this projection or use its parameters");
  }
  return f;
}

void DaeFilter::save(const std::string& path) const {
  learn::Checkpoint ck;
  ck.meta = dae_checkpoint_meta(architecture_, projection_, threshold_,
                                data_hash_.empty() ? "none" : data_hash_);
  ck.tensors = net_->save();
  learn::write_checkpoint(path, ck);
}

void DaeFilter::set_threshold(double threshold) {
  if (!(threshold > 0 && threshold < 1)) {
    throw std::invalid_argument("DAE threshold " + std::to_string(threshold) + " not in (0, 1)");
  }
  threshold_ = threshold;
}

void DaeFilter::check_projection(const TopDownProjection& projection) const {
  if (!same(projection.params, projection_) || projection.size != projection_.size()) {
    throw InputError((source_.empty() ? std::string("untrained DAE") : source_) +
                     ": network made for a " + describe(projection_) + " projection, given a " +
                     describe(projection.params) + " one");
  }
}

std::vector<float> DaeFilter::logits(const TopDownProjection& projection) const {
  check_projection(projection);
  const std::size_t pixels = projection.height.size();
  std::vector<float> input(2 * pixels);
  dae_input_planes(projection, input.data());
  std::vector<float> l(pixels);
  const auto start = std::chrono::steady_clock::now();
  net_->logits(input.data(), projection.size, l.data());
  last_inference_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return l;
}

std::vector<float> DaeFilter::probability(const TopDownProjection& projection) const {
  std::vector<float> p = logits(projection);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = projection.count[i] == 0 ? 0.0f : 1.0f / (1.0f + std::exp(-p[i]));
  }
  return p;
}

std::vector<std::uint8_t> DaeFilter::mask(const TopDownProjection& projection) const {
  check_projection(projection);
  // The network sees the occupied pixels with a finite height (as dae_input_planes).
  std::vector<std::int32_t> pixels;
  std::vector<float> heights;
  const std::size_t n = projection.height.size();
  const auto take = [&](std::size_t i) {
    if (projection.count[i] == 0 || !std::isfinite(projection.height[i])) return;
    pixels.push_back(static_cast<std::int32_t>(i));
    heights.push_back(projection.height[i]);
  };
  if (!projection.occupied.empty()) {
    pixels.reserve(projection.occupied.size());
    heights.reserve(projection.occupied.size());
    for (std::int32_t i : projection.occupied) take(static_cast<std::size_t>(i));
  } else {
    for (std::size_t i = 0; i < n; ++i) take(i);
  }
  std::vector<float> l(pixels.size());
  const auto start = std::chrono::steady_clock::now();
  net_->sparse_logits(pixels.data(), heights.data(), pixels.size(), projection.size, l.data());
  last_inference_s_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // p > t is the logit exceeding log(t / (1 - t)) (up to float rounding): no sigmoid.
  const float cut = static_cast<float>(std::log(threshold_ / (1.0 - threshold_)));
  std::vector<std::uint8_t> keep(n, 0);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    keep[static_cast<std::size_t>(pixels[k])] = l[k] > cut ? 1 : 0;
  }
  return keep;
}

PointCloud DaeFilter::filter(const PointCloud& input, DaeMode mode) const {
  // Non-finite points are dropped here: a NaN height would poison its pixel's mean.
  const bool all_finite = std::all_of(input.xyz.begin(), input.xyz.end(),
                                      [](const Eigen::Vector3f& p) { return p.allFinite(); });
  PointCloud finite_copy;
  if (!all_finite) {
    const bool full = input.consistent();
    for (std::size_t i = 0; i < input.size(); ++i) {
      if (!input.xyz[i].allFinite()) continue;
      if (full) {
        finite_copy.push_back(input.xyz[i], input.intensity[i], input.time_s[i], input.ring[i],
                              input.label[i]);
      } else {
        finite_copy.push_back(input.xyz[i]);
      }
    }
  }
  const PointCloud& cloud = all_finite ? input : finite_copy;
  const TopDownProjection projection = project_top_down(cloud, projection_);
  if (std::none_of(projection.point_pixel.begin(), projection.point_pixel.end(),
                   [](std::int32_t pixel) { return pixel >= 0; })) {
    last_inference_s_ = 0.0;
    return PointCloud{};
  }
  const std::vector<std::uint8_t> keep = mask(projection);
  if (mode == DaeMode::projection) return unproject(projection, keep);
  if (mode == DaeMode::centroid) return pixel_centroids(cloud, projection, keep);
  if (mode == DaeMode::voxel) {
    return pixel_centroids(cloud, projection, keep, voxel_cells_ * projection_.cell_m,
                           voxel_cells_);
  }
  const std::vector<std::size_t> idx = points_in_kept_pixels(cloud, projection_, keep);
  PointCloud out;
  out.reserve(idx.size());
  const bool full = cloud.consistent();
  for (std::size_t i : idx) {
    if (full) {
      out.push_back(cloud.xyz[i], cloud.intensity[i], cloud.time_s[i], cloud.ring[i],
                    cloud.label[i]);
    } else {
      out.push_back(cloud.xyz[i]);
    }
  }
  return out;
}

}  // namespace sb::est
