#include "tools/runners/odometry_source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "core/error.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "tools/run/scenario_file.hpp"
#include "tools/runners/lidar_setup.hpp"

namespace sb::tools {

namespace {

using scenario::error_at;

std::vector<std::filesystem::path> bin_files(const scenario::Value& dir_value,
                                             const std::string& key) {
  const std::filesystem::path dir = dir_value.as_string();
  if (dir.empty()) throw error_at(dir_value, "'" + key + "' is not set: a folder of .bin scans");
  if (!std::filesystem::is_directory(dir)) {
    throw error_at(dir_value, key + " '" + dir.string() + "' is not a folder of .bin scans");
  }
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() == ".bin") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw error_at(dir_value, "'" + dir.string() + "' holds no .bin scans");
  return files;
}

// The LIDAR pose of each of a KITTI sequence's `scans` scans: its camera poses (and times) made
// LIDAR poses by the calibration's Tr. Throws InputError naming the file or key.
Trajectory kitti_lidar_poses(const scenario::Value& k, std::size_t scans) {
  if (k.at("poses").as_string().empty()) {
    throw error_at(k, "a KITTI source needs 'poses' (the ground truth)");
  }
  if (k.at("calib").as_string().empty()) {
    throw error_at(k, "a KITTI source needs 'calib' (its Tr turns camera poses into LIDAR poses)");
  }
  const Trajectory cam =
      io::read_kitti_trajectory(k.at("poses").as_string(), k.at("times").as_string());
  if (cam.size() < scans) {
    throw error_at(k.at("poses"), "holds " + std::to_string(cam.size()) + " poses for " +
                                      std::to_string(scans) + " scans");
  }
  return cam.conjugated(io::read_kitti_calib(k.at("calib").as_string()).velo_to_cam());
}

LidarSequence load_kitti(const scenario::Value& k, std::size_t first, std::size_t count) {
  LidarSequence seq;
  seq.name = "kitti";
  const auto files = bin_files(k.at("velodyne_dir"), "velodyne_dir");
  const Trajectory lidar = kitti_lidar_poses(k, files.size());
  const std::size_t end = count == 0 ? files.size() : std::min(files.size(), first + count);
  for (std::size_t i = first; i < end; ++i) {
    seq.scans.push_back(io::read_kitti_scan(files[i]));
    seq.ground_truth.push_back(lidar.stamps_s[i], lidar.poses[i]);
  }
  return seq;
}

LidarSequence load_nclt(const scenario::Value& n, std::size_t first, std::size_t count) {
  LidarSequence seq;
  seq.name = "nclt";
  const auto files = bin_files(n.at("velodyne_sync_dir"), "velodyne_sync_dir");
  const std::string gt_path = n.at("ground_truth").as_string();
  if (gt_path.empty()) {
    throw error_at(n, "an NCLT source needs 'ground_truth' (the ground-truth CSV)");
  }
  const Trajectory gt = io::read_nclt_ground_truth(gt_path);
  if (gt.size() == 0) throw InputError::in_file(gt_path, "holds no ground-truth pose");
  const std::size_t end = count == 0 ? files.size() : std::min(files.size(), first + count);
  for (std::size_t i = first; i < end; ++i) {
    // velodyne_sync scans are named by their time stamp, <utime>.bin in microseconds.
    const std::string stem = files[i].stem().string();
    if (stem.empty() || stem.size() > 19 ||
        stem.find_first_not_of("0123456789") != std::string::npos) {
      throw InputError::in_file(files[i].string(),
                                "is not named <utime>.bin (a time stamp in microseconds), as "
                                "NCLT's velodyne_sync scans are");
    }
    const double t = 1e-6 * static_cast<double>(std::stoull(stem));
    if (t < gt.stamps_s.front() || t > gt.stamps_s.back()) continue;  // outside the ground truth
    seq.scans.push_back(io::read_nclt_sync_scan(files[i]));
    seq.ground_truth.push_back(t, gt.at(t));
  }
  return seq;
}

LidarSequence load_sim(const scenario::Value& resolved, const RandomStream& root,
                       double held_out_fraction, const std::string& name) {
  LidarSequence seq;
  seq.name = name;
  auto setup = make_lidar_setup(resolved, root);
  const std::size_t first = held_out_begin(setup->sweeps, held_out_fraction);
  seq.scans.resize(setup->sweeps);
  for (std::size_t k = 0; k < setup->sweeps; ++k) {
    const double t = setup->sweep_start_s(k);
    seq.ground_truth.push_back(t, setup->lidar_pose(t));
    if (k >= first) seq.scans[k] = simulate_sweep(*setup, k, root).cloud;
  }
  return seq;
}

// Each session is a lidar scenario of its own: its seed, world, platform and lidar sections. An
// empty list is refused by check_odometry_source.
std::vector<LidarSequence> load_sessions(const scenario::Value& list, double held_out_fraction) {
  std::vector<LidarSequence> out;
  for (const auto& item : list.items()) {
    const scenario::Value& file = item.at("scenario");
    const ScenarioFile session = load_scenario(file.as_string());
    if (!session.resolved.find("lidar") || !session.resolved.find("world")) {
      throw error_at(file, "session '" + file.as_string() +
                               "' is not a simulated LIDAR scenario (runner: lidar)");
    }
    spdlog::info("session {}: simulating", session.name);
    out.push_back(
        load_sim(session.resolved, RandomStream(session.seed), held_out_fraction, session.name));
  }
  return out;
}

}  // namespace

void add_odometry_source_schema(scenario::Section& s) {
  s.add_choice("kind", {"kitti", "nclt", "sim", "sessions"}, "kitti",
               "kitti: a KITTI sequence folder; nclt: an NCLT session; sim: the scenario's world, "
               "platform and lidar sections; sessions: several simulated sessions, each a lidar "
               "scenario file");
  scenario::Section& sessions =
      s.add_list("sessions", "kind sessions: the sessions; the pairs are shared out evenly");
  sessions.add_required_path("scenario", "a lidar scenario file (its seed, world, route, sensor)");
  s.add_int("first", 0, "first scan used").range(0, 1e9);
  s.add_int("count", 0, "scans used; 0 = all").range(0, 1e9);
  scenario::Section& k = s.add_section("kitti", "a KITTI odometry sequence");
  k.add_path("velodyne_dir", "", "folder of velodyne .bin scans");
  k.add_path("poses", "", "camera-0 poses (poses/XX.txt; 13 columns with an index also read)");
  k.add_path("times", "", "times.txt; empty: 0.1 s a frame");
  k.add_path("calib", "", "calib.txt with Tr");
  scenario::Section& n = s.add_section("nclt", "an NCLT session");
  n.add_path("velodyne_sync_dir", "", "folder of velodyne_sync/<utime>.bin scans");
  n.add_path("ground_truth", "", "ground-truth CSV (utime, x, y, z, roll, pitch, heading)");
}

void check_odometry_source(const scenario::Value& source) {
  const std::string kind = source.at("kind").as_string();
  if (kind == "sessions" && source.at("sessions").items().empty()) {
    throw error_at(source.at("sessions"),
                   "a 'sessions' source needs at least one entry in 'sessions'");
  }
  if (kind != "kitti" && kind != "nclt") return;
  const scenario::Value& section = source.at(kind);
  const std::string key = kind == "kitti" ? "velodyne_dir" : "velodyne_sync_dir";
  const std::size_t scans = bin_files(section.at(key), key).size();
  const scenario::Value& first_value = source.at("first");
  const auto first = static_cast<std::size_t>(first_value.as_int());
  const auto count = static_cast<std::size_t>(source.at("count").as_int());
  const std::size_t used = first >= scans ? 0
                           : count == 0   ? scans - first
                                          : std::min(count, scans - first);
  if (used < 2) {
    const scenario::Value& at = count == 1 && first < scans ? source.at("count") : first_value;
    throw error_at(at, "first " + std::to_string(first) + " and count " + std::to_string(count) +
                           " leave " + std::to_string(used) + " of the " + std::to_string(scans) +
                           " scans in " + key + " '" + section.at(key).as_string() +
                           "'; odometry needs at least 2");
  }
  // The poses, their times and the calibration are read here too, so that a count that does not
  // fit is found before the run starts.
  if (kind == "kitti") kitti_lidar_poses(section, scans);
}

std::size_t held_out_begin(std::size_t scans, double held_out_fraction) {
  if (scans < 2) return 0;
  return std::min(scans - 2,
                  static_cast<std::size_t>(static_cast<double>(scans) * (1.0 - held_out_fraction)));
}

std::vector<LidarSequence> load_lidar_sequences(const scenario::Value& resolved,
                                                const RandomStream& root,
                                                double held_out_fraction) {
  const scenario::Value& s = resolved.find_path("odometry")->at("source");
  const std::string kind = s.at("kind").as_string();
  const auto first = static_cast<std::size_t>(s.at("first").as_int());
  const auto count = static_cast<std::size_t>(s.at("count").as_int());
  std::vector<LidarSequence> out;
  if (kind == "kitti") {
    out.push_back(load_kitti(s.at("kitti"), first, count));
  } else if (kind == "nclt") {
    out.push_back(load_nclt(s.at("nclt"), first, count));
  } else if (kind == "sim") {
    out.push_back(load_sim(resolved, root, held_out_fraction, "sim"));
  } else {
    out = load_sessions(s.at("sessions"), held_out_fraction);
  }
  for (const LidarSequence& seq : out) {
    if (seq.scans.size() < 2) {
      throw error_at(s, seq.name + " gives " + std::to_string(seq.scans.size()) +
                            " scan(s); odometry needs at least 2");
    }
    spdlog::info("{} sequence: {} scans", seq.name, seq.scans.size());
  }
  return out;
}

}  // namespace sb::tools
