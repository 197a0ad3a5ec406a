// Training the DAE: scans from KITTI-layout folders, noisy/clean projection pairs, the shared fit
// loop, and the weights file with its projection and data provenance.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/random/stream.hpp"
#include "core/types/point_label.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/runtime.hpp"
#include "estimators/lidar/dae.hpp"
#include "estimators/lidar/dae_internal.hpp"
#include "estimators/lidar/dae_network.hpp"

namespace sb::est {

namespace fs = std::filesystem;

namespace {

std::string num(double v) { return dae_number(v); }

bool finite(const Eigen::Vector3f& p) { return p.allFinite(); }

bool has_noise_labels(const PointCloud& c) {
  return std::any_of(c.label.begin(), c.label.end(),
                     [](std::int32_t l) { return label_is_noise(l); });
}

// Uniform noise points inside the scan's field of view: the horizontal range up to the farthest
// return, the elevation between the lowest and highest beam seen, the height between the lowest
// and highest return (a box sample, rejected outside that volume, is uniform in it).
void add_uniform_noise(PointCloud& cloud, std::size_t count, RandomStream& rng) {
  float r_max = 0, z_min = std::numeric_limits<float>::max(), z_max = -z_min;
  float el_min = 10, el_max = -10;
  for (const auto& p : cloud.xyz) {
    const float r = std::hypot(p.x(), p.y());
    r_max = std::max(r_max, r);
    z_min = std::min(z_min, p.z());
    z_max = std::max(z_max, p.z());
    if (r > 0.5f) {
      const float el = std::atan2(p.z(), r);
      el_min = std::min(el_min, el);
      el_max = std::max(el_max, el);
    }
  }
  if (r_max <= 0.5f || !(z_max > z_min) || !(el_max > el_min)) return;
  const std::uint32_t noise = encode_label(kNoiseClass, -1);
  std::size_t added = 0;
  for (std::size_t tries = 0; added < count && tries < 100 * count; ++tries) {
    const double x = rng.uniform(-r_max, r_max), y = rng.uniform(-r_max, r_max);
    const double z = rng.uniform(z_min, z_max);
    const double r = std::hypot(x, y);
    if (r > r_max || r < 0.5) continue;
    const double el = std::atan2(z, r);
    if (el < el_min || el > el_max) continue;
    cloud.push_back(Eigen::Vector3d(x, y, z).cast<float>(), 0.0f, 0.0f, 0,
                    static_cast<std::int32_t>(noise));
    ++added;
  }
}

// One training pair as planes: input (height, occupancy) and target (clean occupancy).
struct Sample {
  std::vector<float> input;   // 2 * size^2
  std::vector<float> target;  // size^2
};

Sample make_sample(const PointCloud& cloud, const DaeTrainOptions& o, std::size_t index) {
  const PointCloud noisy = dae_noisy_cloud(cloud, o, index);
  PointCloud clean;
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    if (!label_is_noise(noisy.label[i])) clean.push_back(noisy.xyz[i]);
  }
  const TopDownProjection in = project_top_down(noisy, o.projection);
  const TopDownProjection tg = project_top_down(clean, o.projection);
  Sample s;
  s.input.resize(2 * in.height.size());
  dae_input_planes(in, s.input.data());
  s.target.resize(tg.count.size());
  for (std::size_t i = 0; i < tg.count.size(); ++i) s.target[i] = tg.count[i] > 0 ? 1.0f : 0.0f;
  return s;
}

std::vector<std::uint32_t> read_labels(const fs::path& path, std::size_t points) {
  const std::string bytes = io::read_file(path);
  if (bytes.size() != 4 * points) {
    throw InputError::in_file(path.string(), "holds " + std::to_string(bytes.size() / 4) +
                                                 " labels for a scan of " + std::to_string(points) +
                                                 " points");
  }
  std::vector<std::uint32_t> labels(points);
  for (std::size_t i = 0; i < points; ++i) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + 4 * i);
    labels[i] = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  }
  return labels;
}

PointCloud read_scan(const fs::path& bin, const fs::path& dir) {
  PointCloud c = io::read_kitti_scan(bin);
  const fs::path label = dir / "labels" / (bin.stem().string() + ".label");
  if (fs::exists(label)) {
    const auto labels = read_labels(label, c.size());
    for (std::size_t i = 0; i < c.size(); ++i) c.label[i] = static_cast<std::int32_t>(labels[i]);
  }
  return c;
}

std::vector<fs::path> list_scans(const fs::path& dir, int max_scans, double first_fraction) {
  const fs::path velo = dir / "velodyne";
  if (!fs::is_directory(velo)) {
    throw InputError::in_file(dir.string(),
                              "no velodyne/ folder (expected the KITTI layout of "
                              "`statebench generate`)");
  }
  std::vector<fs::path> scans;
  for (const auto& e : fs::directory_iterator(velo)) {
    if (e.is_regular_file() && e.path().extension() == ".bin") scans.push_back(e.path());
  }
  std::sort(scans.begin(), scans.end());
  if (first_fraction < 1.0 && !scans.empty()) {
    const auto keep =
        static_cast<std::size_t>(std::ceil(first_fraction * static_cast<double>(scans.size())));
    scans.resize(std::clamp<std::size_t>(keep, 1, scans.size()));
  }
  if (max_scans > 0 && scans.size() > static_cast<std::size_t>(max_scans)) {
    std::vector<fs::path> picked;
    for (int i = 0; i < max_scans; ++i) {
      picked.push_back(scans[static_cast<std::size_t>(i) * scans.size() / max_scans]);
    }
    scans = picked;
  }
  if (scans.empty()) throw InputError::in_file(velo.string(), "holds no .bin scans");
  return scans;
}

std::size_t held_out(std::size_t n, double fraction) {
  if (n < 2) return 0;
  const auto k = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
  return std::clamp<std::size_t>(k, 1, n - 1);
}

std::string hex64(std::uint64_t v) {
  char text[20];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

void check_options(const DaeTrainOptions& o) {
  if (!(o.validation_fraction > 0 && o.validation_fraction < 1)) {
    throw std::invalid_argument("train_dae: validation fraction " +
                                std::to_string(o.validation_fraction) + " not in (0, 1)");
  }
  if (!(o.noise_fraction >= 0 && o.noise_fraction <= 10) || !(o.learning_rate > 0) ||
      o.threads < 1 || !(o.threshold > 0 && o.threshold < 1) ||
      !(o.first_fraction > 0 && o.first_fraction <= 1)) {
    throw std::invalid_argument(
        "train_dae: noise fraction must be in [0, 10], learning rate > 0, threads >= 1, "
        "threshold in (0, 1) and first fraction in (0, 1]");
  }
  check_architecture(o.architecture, o.projection, "train_dae");
}

DaeTrainResult train_samples(const std::vector<Sample>& train, const std::vector<Sample>& val,
                             const DaeTrainOptions& o, const std::string& out_path,
                             const std::string& data_hash, const DaeProgressCallback& progress) {
  if (train.empty() || val.empty()) {
    throw InputError("train_dae: needs at least 2 scans (training and validation), got " +
                     std::to_string(train.size() + val.size()));
  }
  learn::set_threads(o.threads, 1);
  learn::seed_torch(RandomStream(o.seed).substream("dae/torch").next_u64());
  DaeNetwork net(o.architecture);
  try {
    net.to_device(o.device);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("train_dae: ") + e.what());
  }
  net.start_training(o.learning_rate);
  const int size = o.projection.size();
  const std::size_t pixels = static_cast<std::size_t>(size) * size;

  std::vector<float> in_buf, tg_buf, w_buf;
  std::string best;
  learn::FitCallbacks cb;
  cb.train_batch = [&](const std::vector<std::size_t>& batch) {
    in_buf.clear();
    tg_buf.clear();
    w_buf.clear();
    for (std::size_t i : batch) {
      const Sample& s = train[i];
      in_buf.insert(in_buf.end(), s.input.begin(), s.input.end());
      tg_buf.insert(tg_buf.end(), s.target.begin(), s.target.end());
      w_buf.insert(w_buf.end(), s.input.begin() + static_cast<std::ptrdiff_t>(pixels),
                   s.input.end());
    }
    return net.train_batch(in_buf.data(), tg_buf.data(), w_buf.data(),
                           static_cast<int>(batch.size()), size);
  };
  cb.validation_loss = [&] {
    double sum = 0;
    for (const Sample& s : val) {
      sum += net.loss(s.input.data(), s.target.data(), s.input.data() + pixels, 1, size);
    }
    return sum / static_cast<double>(val.size());
  };
  cb.keep_best = [&] { best = net.save(); };
  cb.restore_best = [&] { net.load(best); };
  learn::FitOptions fo;
  fo.epochs = o.epochs;
  fo.patience = o.patience;
  fo.batch_size = o.batch_size;
  fo.seed = RandomStream(o.seed).substream("dae/shuffle").next_u64();

  DaeTrainResult r;
  r.fit = learn::fit(train.size(), fo, cb, progress);
  r.train_scans = train.size();
  r.validation_scans = val.size();
  r.data_manifest_hash = data_hash;
  r.out_path = out_path;

  std::vector<float> p(pixels);
  double seconds = 0;
  for (const Sample& s : val) {
    const auto t0 = std::chrono::steady_clock::now();
    net.predict(s.input.data(), size, p.data());
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    for (std::size_t i = 0; i < pixels; ++i) {
      if (s.input[pixels + i] == 0) continue;
      const bool clean = s.target[i] > 0, kept = p[i] > o.threshold;
      (clean ? r.validation_quality.clean_pixels : r.validation_quality.noise_pixels) += 1;
      if (kept) (clean ? r.validation_quality.clean_kept : r.validation_quality.noise_kept) += 1;
    }
  }
  r.inference_s = seconds / static_cast<double>(val.size());

  learn::Checkpoint ck;
  auto& m = ck.meta;
  m = dae_checkpoint_meta(o.architecture, o.projection, o.threshold, data_hash);
  m["data.train_scans"] = std::to_string(train.size());
  m["data.validation_scans"] = std::to_string(val.size());
  m["data.noise_fraction"] = num(o.noise_fraction);
  m["data.first_fraction"] = num(o.first_fraction);
  m["train.device"] = learn::device_name(o.device);
  m["train.seed"] = std::to_string(o.seed);
  m["train.epochs_run"] = std::to_string(r.fit.validation_loss.size());
  m["train.best_epoch"] = std::to_string(r.fit.best_epoch);
  m["train.best_validation_loss"] = num(r.fit.best_validation_loss);
  m["train.learning_rate"] = num(o.learning_rate);
  m["train.batch_size"] = std::to_string(o.batch_size);
  m["validation.precision"] = num(r.validation_quality.precision());
  m["validation.recall"] = num(r.validation_quality.recall());
  m["validation.noise_removed"] = num(r.validation_quality.noise_removed());
  ck.tensors = net.save();
  learn::write_checkpoint(out_path, ck);
  return r;
}

}  // namespace

PointCloud dae_noisy_cloud(const PointCloud& cloud, const DaeTrainOptions& o,
                           std::size_t scan_index) {
  const bool labelled = cloud.consistent() && has_noise_labels(cloud);
  if (o.noise == DaeNoiseSource::labels && !labelled) {
    throw InputError("DAE training: scan " + std::to_string(scan_index) +
                     " has no noise-labelled points (noise source `labels`)");
  }
  const bool use_labels = labelled && o.noise != DaeNoiseSource::uniform;
  PointCloud out;
  out.reserve(cloud.size() + static_cast<std::size_t>(o.noise_fraction * cloud.size()) + 1);
  std::size_t clean = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!finite(cloud.xyz[i])) continue;
    const std::int32_t label = cloud.consistent() ? cloud.label[i] : -1;
    if (label_is_noise(label) && !use_labels) continue;
    out.push_back(cloud.xyz[i], 0.0f, 0.0f, 0, label);
    clean += label_is_noise(label) ? 0 : 1;
  }
  if (!use_labels) {
    RandomStream rng =
        RandomStream(o.seed).substream("dae/noise").substream(std::to_string(scan_index));
    add_uniform_noise(out, static_cast<std::size_t>(std::lround(o.noise_fraction * clean)), rng);
  }
  return out;
}

DaeTrainResult train_dae_on_clouds(const std::vector<PointCloud>& clouds,
                                   const DaeTrainOptions& options, const std::string& out_path,
                                   const DaeProgressCallback& progress) {
  check_options(options);
  const std::size_t n_val = held_out(clouds.size(), options.validation_fraction);
  std::vector<Sample> train, val;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    (i + n_val < clouds.size() ? train : val).push_back(make_sample(clouds[i], options, i));
  }
  return train_samples(train, val, options, out_path, "none", progress);
}

DaeTrainResult train_dae(const DaeTrainOptions& options, const std::string& out_path,
                         const DaeProgressCallback& progress) {
  check_options(options);
  if (options.data_dirs.empty()) throw InputError("train_dae: no data folder given");
  std::vector<Sample> train, val;
  std::string manifests;
  std::size_t index = 0;
  const int per_dir =
      options.max_scans > 0
          ? std::max(2, options.max_scans / static_cast<int>(options.data_dirs.size()))
          : 0;
  for (const std::string& dir : options.data_dirs) {
    const fs::path manifest = fs::path(dir) / "manifest.json";
    manifests += fs::exists(manifest) ? io::read_file(manifest) : "(no manifest: " + dir + ")";
    manifests.push_back('\0');
    const std::vector<fs::path> scans = list_scans(dir, per_dir, options.first_fraction);
    const std::size_t n_val = held_out(scans.size(), options.validation_fraction);
    for (std::size_t i = 0; i < scans.size(); ++i, ++index) {
      (i + n_val < scans.size() ? train : val)
          .push_back(make_sample(read_scan(scans[i], dir), options, index));
    }
  }
  return train_samples(train, val, options, out_path, hex64(fnv1a64(manifests)), progress);
}

}  // namespace sb::est
