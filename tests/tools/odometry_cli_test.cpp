// The odometry runner through the CLI: several simulated sessions as one source, the raw-cloud
// seed protocol, its figures, the DAE device and training-fraction options.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/io/atomic_file.hpp"
#include "core/io/csv.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/report/canvas.hpp"
#include "estimators/learn/runtime.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

namespace fs = std::filesystem;

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

report::PngBytes png_bytes(const fs::path& p) {
  const std::string s = io::read_file(p);
  return report::PngBytes(s.begin(), s.end());
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

fs::path only_subfolder(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory()) found.push_back(e.path());
  }
  EXPECT_EQ(found.size(), 1u) << dir;
  return found.empty() ? dir : found.front();
}

// World, route and sensor of scenarios/ci/odometry_sim_campus.yaml: 12 HDL-32E sweeps.
std::string sim_sections(int seed) {
  return "seed: " + std::to_string(seed) + R"(
world:
  kind: campus
  seed: 5
  size_m: 120
  campus:
    tree_count: 30
platform:
  kind: waypoints
  waypoints:
    - {x_m: 36, y_m: -20, speed_mps: 3}
    - {x_m: 36, y_m: 20, speed_mps: 3}
lidar:
  sensor: hdl32e
  mount_xyz_m: [0, 0, 1.5]
  sweeps: 12
  start_s: 1.0
  options:
    rolling_shutter: false
    training_noise: true
)";
}

std::string dae_weights() {
  return (test::source_dir() / "models" / "weights" / "dae_small.pt").string();
}

std::string odometry_tail(const std::string& source, int count, const std::string& methods,
                          double source_voxel_m = 0.0) {
  return "odometry:\n  source:\n" + source +
         "  protocol: pairs\n  pairs:\n    count: " + std::to_string(count) +
         "\n    held_out_fraction: 0.5\n    max_gap_frames: 2\n  registration:\n"
         "    source_voxel_m: " +
         std::to_string(source_voxel_m) + "\n  methods: [" + methods +
         "]\n  dae:\n    weights: " + dae_weights() + "\n";
}

nlohmann::json run_metrics(const fs::path& scenario, const fs::path& out) {
  const auto r = test::run_command(exe() + " run " + q(scenario) + " --out " + q(out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const fs::path dir = only_subfolder(only_subfolder(out));
  return nlohmann::json::parse(io::read_file(dir / "metrics.json"));
}

TEST(ToolsOdometry, OneSessionEqualsTheSimSourceAndTwoShareThePairs) {
  const fs::path dir = test::scratch_dir("odometry-sessions");
  write(dir / "a.yaml", "name: a\nrunner: lidar\n" + sim_sections(21));
  write(dir / "b.yaml", "name: b\nrunner: lidar\n" + sim_sections(22));
  // The same sweeps as a `sim` source: the session keeps its own seed, the pairs the odometry
  // scenario's.
  write(dir / "sim.yaml", "name: sim\nrunner: odometry\n" + sim_sections(21) +
                              odometry_tail("    kind: sim\n", 4, "plane-icp, dae+plane-icp"));
  write(dir / "one.yaml",
        "name: one\nrunner: odometry\nseed: 21\n" +
            odometry_tail("    kind: sessions\n    sessions:\n      - {scenario: a.yaml}\n", 4,
                          "plane-icp, dae+plane-icp"));
  write(dir / "two.yaml", "name: two\nrunner: odometry\nseed: 21\n" +
                              odometry_tail("    kind: sessions\n    sessions:\n      - {scenario: "
                                            "a.yaml}\n      - {scenario: b.yaml}\n",
                                            5, "plane-icp", 0.5));
  const nlohmann::json sim = run_metrics(dir / "sim.yaml", dir / "out-sim");
  const nlohmann::json one = run_metrics(dir / "one.yaml", dir / "out-one");
  const nlohmann::json two = run_metrics(dir / "two.yaml", dir / "out-two");

  ASSERT_TRUE(sim.contains("methods")) << sim.dump();
  ASSERT_TRUE(one.contains("methods")) << one.dump();
  for (const char* m : {"plane-icp", "dae+plane-icp"}) {
    EXPECT_EQ(sim["methods"][m]["translation_m"], one["methods"][m]["translation_m"]) << m;
    EXPECT_EQ(sim["methods"][m]["rotation_deg"], one["methods"][m]["rotation_deg"]) << m;
    EXPECT_EQ(sim["methods"][m]["points_mean"], one["methods"][m]["points_mean"]) << m;
  }
  EXPECT_EQ(one["sequence"]["source"], "a");
  EXPECT_EQ(two["sequence"]["sequences"], 2);
  EXPECT_EQ(two["sequence"]["source"], "a, b");
  EXPECT_EQ(two["methods"]["plane-icp"]["pairs"], 5);
  // The preset's 0.5 m source voxels, 15 % noise points: within the CI scenario's 5 cm.
  EXPECT_LT(two["methods"]["plane-icp"]["translation_m"]["mean"].get<double>(), 0.05);
  EXPECT_LT(two["methods"]["plane-icp"]["rotation_deg"]["mean"].get<double>(), 0.3);
  // The DAE shrinks the cloud to one point a kept pixel.
  EXPECT_LT(one["methods"]["dae+plane-icp"]["points_mean"].get<double>(),
            0.5 * one["methods"]["plane-icp"]["points_mean"].get<double>());
}

TEST(ToolsOdometry, PairsCsvHoldsEveryPairAndTheDaeInversionsDiffer) {
  const fs::path dir = test::scratch_dir("odometry-pairs-csv");
  const std::string methods =
      "plane-icp, dae+plane-icp, dae-centroid+plane-icp, dae-voxel+plane-icp";
  write(dir / "s.yaml", "name: s\nrunner: odometry\n" + sim_sections(21) +
                            odometry_tail("    kind: sim\n", 4, methods));
  const nlohmann::json m = run_metrics(dir / "s.yaml", dir / "out");
  ASSERT_TRUE(m.contains("methods")) << m.dump();
  const fs::path run = only_subfolder(only_subfolder(dir / "out"));
  const io::CsvTable t = io::read_csv(run / "pairs.csv");
  ASSERT_EQ(t.header.size(), 14u);
  EXPECT_EQ(t.header[6], "translation_error_m");
  ASSERT_EQ(t.rows.size(), 16u);  // 4 methods x 4 pairs
  for (const char* name :
       {"plane-icp", "dae+plane-icp", "dae-centroid+plane-icp", "dae-voxel+plane-icp"}) {
    double sum_t = 0.0, sum_r = 0.0;
    int rows = 0;
    for (const auto& row : t.rows) {
      if (row[0] != name) continue;
      ++rows;
      sum_t += std::stod(row[6]);
      sum_r += std::stod(row[7]);
      EXPECT_GT(std::stod(row[4]), 0.05) << "the true motion of a pair, metres";
    }
    EXPECT_EQ(rows, 4) << name;
    EXPECT_NEAR(sum_t / 4, m["methods"][name]["translation_m"]["mean"].get<double>(), 1e-5);
    EXPECT_NEAR(sum_r / 4, m["methods"][name]["rotation_deg"]["mean"].get<double>(), 1e-5);
  }
  // Same mask, so the centroid inversion keeps one point a pixel as the seed's does; the voxel
  // one keeps the height of walls and trees: more points, and far more accurate translation
  // than the pixel centres on these raw clouds.
  const auto points = [&](const char* name) {
    return m["methods"][name]["points_mean"].get<double>();
  };
  const auto translation = [&](const char* name) {
    return m["methods"][name]["translation_m"]["mean"].get<double>();
  };
  EXPECT_EQ(points("dae-centroid+plane-icp"), points("dae+plane-icp"));
  EXPECT_GT(points("dae-voxel+plane-icp"), 1.2 * points("dae+plane-icp"));
  EXPECT_LT(points("dae-voxel+plane-icp"), 0.5 * points("plane-icp"));
  EXPECT_LT(translation("dae-voxel+plane-icp"), 0.6 * translation("dae+plane-icp"));

  // registration.normal_neighbours reaches plane-ICP's normals; out of range it is refused with
  // its line.
  const std::string tail = odometry_tail("    kind: sim\n", 4, "plane-icp");
  const auto with_neighbours = [&](const std::string& k) {
    std::string t = tail;
    const std::string at = "    source_voxel_m: ";
    t.insert(t.find(at), "    normal_neighbours: " + k + "\n");
    return "name: s\nrunner: odometry\n" + sim_sections(21) + t;
  };
  write(dir / "k40.yaml", with_neighbours("40"));
  const nlohmann::json k40 = run_metrics(dir / "k40.yaml", dir / "out-k40");
  ASSERT_TRUE(k40.contains("methods")) << k40.dump();
  EXPECT_NE(k40["methods"]["plane-icp"]["translation_m"]["mean"].get<double>(),
            translation("plane-icp"));
  write(dir / "k100.yaml", with_neighbours("100"));
  const auto r = test::run_command(exe() + " validate " + q(dir / "k100.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("k100.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("normal_neighbours"), std::string::npos) << r.err;
}

TEST(ToolsOdometry, FiguresShowTheDaeMaskAndTheRegisteredPair) {
  const fs::path dir = test::scratch_dir("odometry-figures");
  write(dir / "s.yaml", "name: s\nrunner: odometry\n" + sim_sections(21) +
                            odometry_tail("    kind: sim\n", 2, "plane-icp, dae+plane-icp"));
  const auto r =
      test::run_command(exe() + " run " + q(dir / "s.yaml") + " --out " + q(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path run = only_subfolder(only_subfolder(dir / "out"));
  const auto dae = report::decode_png(png_bytes(run / "dae_projection.png"));
  EXPECT_EQ(dae.cols, 1500);
  EXPECT_EQ(dae.rows, 800);
  // dae+plane-icp is one of the seed figure's methods; plane-icp is not, and is left out.
  EXPECT_TRUE(fs::exists(run / "overlay_dae+plane-icp.png"));
  EXPECT_FALSE(fs::exists(run / "overlay_plane-icp.png"));
  const auto overlay = report::decode_png(png_bytes(run / "overlay_dae+plane-icp.png"));
  EXPECT_EQ(overlay.cols, 900);
  // The figure draws points, not an empty frame: some pixels are neither white nor grid grey.
  std::size_t inked = 0;
  for (int y = 0; y < overlay.rows; ++y) {
    for (int x = 0; x < overlay.cols; ++x) {
      const report::Rgb c = overlay.at(y, x);
      inked += (c.r < 200 || c.g < 200 || c.b < 200) ? 1 : 0;
    }
  }
  EXPECT_GT(inked, 5000u);
}

TEST(ToolsOdometry, BadSessionsAreRefusedWithTheFile) {
  const fs::path dir = test::scratch_dir("odometry-bad-sessions");
  const fs::path trajectory = test::source_dir() / "scenarios" / "ci" / "kitti07_identity.yaml";
  write(dir / "not_lidar.yaml",
        "name: x\nrunner: odometry\n" +
            odometry_tail("    kind: sessions\n    sessions:\n      - {scenario: " +
                              trajectory.string() + "}\n",
                          2, "plane-icp"));
  auto r =
      test::run_command(exe() + " run " + q(dir / "not_lidar.yaml") + " --out " + q(dir / "out1"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("not_lidar.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not a simulated LIDAR scenario"), std::string::npos) << r.err;

  write(dir / "sequential.yaml",
        "name: x\nrunner: odometry\nodometry:\n  protocol: sequential\n  source:\n    kind: "
        "sessions\n    sessions:\n      - {scenario: a.yaml}\n");
  r = test::run_command(exe() + " validate " + q(dir / "sequential.yaml"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the sequential protocol runs on one sequence"), std::string::npos) << r.err;

  write(dir / "missing.yaml",
        "name: x\nrunner: odometry\n" +
            odometry_tail("    kind: sessions\n    sessions:\n      - {scenario: nowhere.yaml}\n",
                          2, "plane-icp"));
  r = test::run_command(exe() + " run " + q(dir / "missing.yaml") + " --out " + q(dir / "out2"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("nowhere.yaml"), std::string::npos) << r.err;
}

TEST(ToolsOdometry, CudaIsRefusedClearlyWhereThereIsNone) {
  if (learn::cuda_available()) GTEST_SKIP() << "a GPU is present: cuda is a valid device here";
  const fs::path dir = test::scratch_dir("odometry-cuda");
  write(dir / "s.yaml", "name: s\nrunner: odometry\n" + sim_sections(21) +
                            odometry_tail("    kind: sim\n", 2, "dae+plane-icp") +
                            "    device: cuda\n");
  auto r = test::run_command(exe() + " run " + q(dir / "s.yaml") + " --out " + q(dir / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("s.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("device cuda:"), std::string::npos) << r.err;

  r = test::run_command(exe() + " train dae --data " + q(dir) + " --out " + q(dir / "w.pt") +
                        " --device cuda");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("device cuda:"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "w.pt"));
}

TEST(ToolsOdometry, TrainDaeOnTheFirstFractionOfEachFolder) {
  const fs::path dir = test::scratch_dir("odometry-first-fraction");
  write(dir / "g.yaml", "name: g\nrunner: lidar\n" + sim_sections(21) +
                            "    firing_stride: 8\n");  // lidar.options: a light sweep
  auto r =
      test::run_command(exe() + " generate " + q(dir / "g.yaml") + " --out " + q(dir / "data"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::run_command(exe() + " train dae --data " + q(dir / "data") + " --out " +
                        q(dir / "w.pt") + " --epochs 1 --first-fraction 0.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // 12 sweeps, the first 6 used: 2 (20 %, rounded up) held out for validation, 4 trained on.
  EXPECT_NE(r.out.find("trained on 4 scans (2 held out)"), std::string::npos) << r.out;
  const std::string header = io::read_file(dir / "w.pt").substr(0, 4096);
  EXPECT_NE(header.find("data.first_fraction"), std::string::npos);

  r = test::run_command(exe() + " train dae --data " + q(dir / "data") + " --out " +
                        q(dir / "w2.pt") + " --first-fraction 0");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(dir / "w2.pt"));

  // --network fast writes the block network; an unknown network is refused before any work.
  r = test::run_command(exe() + " train dae --data " + q(dir / "data") + " --out " +
                        q(dir / "fast.pt") + " --epochs 1 --network fast");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string fast_header = io::read_file(dir / "fast.pt").substr(0, 4096);
  EXPECT_NE(fast_header.find("arch.block=4"), std::string::npos) << fast_header;
  EXPECT_NE(fast_header.find("arch.width=16"), std::string::npos) << fast_header;
  r = test::run_command(exe() + " train dae --data " + q(dir / "data") + " --out " +
                        q(dir / "w3.pt") + " --network huge");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--network"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "w3.pt"));
}

// train dae checks its --out before it reads a scan (the other trainers do too): an --out that
// cannot be written failed only after the whole training, and one that names a file the training
// reads replaced it, with --force, by the weights.
TEST(ToolsOdometry, TrainDaeChecksItsOutputBeforeReadingScans) {
  const fs::path dir = test::scratch_dir("odometry-dae-out");
  write(dir / "afile", "mine");
  auto r = test::run_command(exe() + " train dae --data " + q(dir / "missing") + " --out " +
                             q(dir / "afile" / "w.pt"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "afile" / "w.pt").string() + ": " +
                       (dir / "afile").string() + " is not a folder"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("velodyne"), std::string::npos) << r.err;
  fs::create_directories(dir / "out_dir");
  r = test::run_command(exe() + " train dae --data " + q(dir / "missing") + " --out " +
                        q(dir / "out_dir") + " --force");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "out_dir").string() + " is a folder"), std::string::npos)
      << r.err;
  // A scan of --data, named by another path: refused with --force too, the scan kept.
  fs::create_directories(dir / "data" / "velodyne");
  write(dir / "data" / "velodyne" / "000000.bin", std::string(16, '\0'));
  const fs::path roundabout = dir / "data" / "velodyne" / ".." / "velodyne" / "000000.bin";
  r = test::run_command(exe() + " train dae --data " + q(dir / "data") + " --out " + q(roundabout) +
                        " --force");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + roundabout.string() + " would replace " +
                       (dir / "data" / "velodyne" / "000000.bin").string() +
                       ", which this command reads (a file of --data)"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(io::read_file(dir / "data" / "velodyne" / "000000.bin"), std::string(16, '\0'));
}

TEST(ToolsOdometry, AnNcltSourceNamesWhatIsWrongWithItsFiles) {
  const fs::path dir = test::scratch_dir("odometry-nclt-bad");
  fs::create_directories(dir / "vs");
  PointCloud cloud;
  for (int i = 0; i < 50; ++i) cloud.push_back(Eigen::Vector3f(1.0f + 0.1f * i, 2.0f, 0.5f));
  io::write_nclt_sync_scan(dir / "vs" / "1300000001000000.bin", cloud);
  io::write_nclt_sync_scan(dir / "vs" / "1300000001500000.bin", cloud);
  write(dir / "empty.csv", "");
  const auto scenario = [&](const std::string& name, const std::string& nclt) {
    write(dir / name, "name: nclt-bad\nrunner: odometry\nodometry:\n  source:\n    kind: nclt\n" +
                          nclt + "  protocol: sequential\n  methods: [plane-icp]\n");
    return test::run_command(exe() + " -q run " + q(dir / name) + " --out " +
                             q(dir / ("runs-" + name)));
  };
  // A ground truth with no pose crashed the run (front() of an empty trajectory).
  auto r = scenario("empty.yaml", "    nclt: {velodyne_sync_dir: vs, ground_truth: empty.csv}\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "empty.csv").string() + ": holds no ground-truth pose"),
            std::string::npos)
      << r.err;
  // A scan not named by its time stamp was an internal error (std::stod).
  Trajectory gt;
  gt.push_back(1300000000.0, geom::Pose::Identity());
  gt.push_back(1300000002.0, geom::Pose::Identity());
  io::write_nclt_ground_truth(dir / "gt.csv", gt);
  io::write_nclt_sync_scan(dir / "vs" / "scan_extra.bin", cloud);
  r = scenario("named.yaml", "    nclt: {velodyne_sync_dir: vs, ground_truth: gt.csv}\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "vs" / "scan_extra.bin").string() + ": is not named <utime>.bin"),
            std::string::npos)
      << r.err;
  // A folder left at its default is named by its key, at the section that lacks it.
  r = scenario("unset.yaml", "    nclt: {ground_truth: gt.csv}\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("unset.yaml:6:11: 'velodyne_sync_dir' is not set"), std::string::npos)
      << r.err;
  // Found before the run, as a missing file is: no run folder is made.
  EXPECT_FALSE(fs::exists(dir / "runs-unset.yaml"));
  r = scenario("missing.yaml", "    nclt: {velodyne_sync_dir: vs, ground_truth: nowhere.csv}\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("missing.yaml:6:49: ground_truth '" + (dir / "nowhere.csv").string() +
                       "' is not a file"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs-missing.yaml"));
  // A first scan beyond the folder's was found only once the run had started.
  r = scenario("beyond.yaml",
               "    first: 5\n    nclt: {velodyne_sync_dir: vs, ground_truth: gt.csv}\n");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("beyond.yaml:6:12: first 5 and count 0 leave 0 of the 3 scans in "
                       "velodyne_sync_dir"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "runs-beyond.yaml"));
}

// A KITTI source's scan range, poses, times and calibration are read by `validate` and before the
// run folder is made, and named there.
TEST(ToolsOdometry, AKittiSourceIsCheckedBeforeTheRun) {
  const fs::path dir = test::scratch_dir("odometry-kitti-bad");
  fs::create_directories(dir / "velodyne");
  PointCloud cloud;
  for (int i = 0; i < 50; ++i) cloud.push_back(Eigen::Vector3f(1.0f + 0.1f * i, 2.0f, 0.5f));
  std::vector<geom::Pose> poses;
  for (int i = 0; i < 3; ++i) {
    io::write_kitti_scan(dir / "velodyne" / ("00000" + std::to_string(i) + ".bin"), cloud);
    poses.push_back(geom::Pose::Identity());
  }
  io::write_kitti_poses(dir / "poses.txt", poses);
  io::write_kitti_times(dir / "times.txt", {0.0, 0.1, 0.2});
  io::write_kitti_times(dir / "short_times.txt", {0.0, 0.1});
  io::write_kitti_poses(dir / "two_poses.txt", {poses[0], poses[1]});
  write(dir / "calib.txt", "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  write(dir / "bad_calib.txt", "P0: 1 2 3\n");
  const auto check = [&](const std::string& name, const std::string& source_keys,
                         const std::string& kitti_keys, const std::string& expected) {
    write(dir / name, "name: kitti-bad\nrunner: odometry\nodometry:\n  source:\n    kind: kitti\n" +
                          source_keys + "    kitti:\n      velodyne_dir: velodyne\n" + kitti_keys +
                          "  protocol: sequential\n  methods: [plane-icp]\n");
    const auto v = test::run_command(exe() + " -q validate " + q(dir / name));
    EXPECT_EQ(v.exit_code, 2) << name << ": " << v.err;
    EXPECT_NE(v.err.find(expected), std::string::npos) << name << ": " << v.err;
    const auto r = test::run_command(exe() + " -q run " + q(dir / name) + " --out " +
                                     q(dir / ("runs-" + name)));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / ("runs-" + name))) << name;
  };
  const std::string good =
      "      poses: poses.txt\n      times: times.txt\n      calib: calib.txt\n";
  check("first.yaml", "    first: 2\n", good,
        "first.yaml:6:12: first 2 and count 0 leave 1 of the 3 scans in velodyne_dir");
  check("count.yaml", "    count: 1\n", good,
        "count.yaml:6:12: first 0 and count 1 leave 1 of the 3 scans in velodyne_dir");
  check("times.yaml", "",
        "      poses: poses.txt\n      times: short_times.txt\n      calib: calib.txt\n",
        (dir / "short_times.txt").string() + ": holds 2 times, expected one per pose");
  check("poses.yaml", "", "      poses: two_poses.txt\n      calib: calib.txt\n",
        "poses.yaml:8:14: holds 2 poses for 3 scans");
  check("calib.yaml", "", "      poses: poses.txt\n      calib: bad_calib.txt\n",
        (dir / "bad_calib.txt").string() + ": no Velodyne-to-camera transform");
  // The same folder with a range that leaves two scans validates.
  write(dir / "good.yaml",
        "name: kitti-good\nrunner: odometry\nodometry:\n  source:\n    kind: kitti\n"
        "    first: 1\n    kitti:\n      velodyne_dir: velodyne\n" +
            good + "  protocol: sequential\n  methods: [plane-icp]\n");
  const auto v = test::run_command(exe() + " -q validate " + q(dir / "good.yaml"));
  EXPECT_EQ(v.exit_code, 0) << v.err;
}

// Keys that leave nothing to register, or a DAE that keeps every pixel or none, are refused at the
// key before the run folder is made: an empty method list ran and reported nothing, a threshold
// of 0 or 1 was an internal error, and a sessions source without sessions passed validation.
TEST(ToolsOdometry, KeysThatLeaveNothingToRegisterAreRefusedBeforeTheRun) {
  const fs::path dir = test::scratch_dir("odometry-degenerate-keys");
  const fs::path sc = test::source_dir() / "scenarios" / "ci" / "odometry_sim_campus.yaml";
  const std::pair<std::string, std::string> cases[] = {
      {"odometry.methods=[]",
       "--set odometry.methods:1:1: 'odometry.methods' must be a list of at least 1 name, got 0"},
      {"odometry.dae.threshold=0",
       "--set odometry.dae.threshold:1:1: odometry.dae.threshold 0 is not within (0, 1)"},
      {"odometry.dae.threshold=1",
       "--set odometry.dae.threshold:1:1: odometry.dae.threshold 1 is not within (0, 1)"},
      {"odometry.source.kind=sessions", "odometry_sim_campus.yaml:"},
      {"odometry.source.kind=sessions",
       "a 'sessions' source needs at least one entry in 'sessions'"},
      // A method named twice was registered twice, its rows and metrics over the first's.
      {"odometry.methods=[point-icp, plane-icp, point-icp]",
       "--set odometry.methods:1:24: odometry.methods lists 'point-icp' twice (first at --set "
       "odometry.methods:1:2); name each once"}};
  for (const auto& [set, message] : cases) {
    const auto v = test::run_command(exe() + " -q validate " + q(sc) + " --set '" + set + "'");
    EXPECT_EQ(v.exit_code, 2) << set << ": " << v.err;
    EXPECT_NE(v.err.find(message), std::string::npos) << set << ": " << v.err;
    const auto r = test::run_command(exe() + " -q run " + q(sc) + " --set '" + set + "' --out " +
                                     q(dir / "runs"));
    EXPECT_EQ(r.exit_code, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << set << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "runs")) << set;
  }
  // A gap as long as the held-out part is skipped; with every gap so long, nothing was
  // registered and the metrics were null with no word why.
  const auto r =
      test::run_command(exe() + " -q run " + q(sc) +
                        " --set odometry.pairs.max_gap_frames=1000 --out " + q(dir / "gap"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--set odometry.pairs.max_gap_frames:1:1: no pair was drawn: every gap "
                       "drawn (1 to max_gap_frames 1000) spans the held-out part"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(only_subfolder(dir / "gap") / "odometry-sim-campus"));
}

// Source voxels too large for the scans are found only once a pair is registered; the error named
// the method and blamed the initial guess and the correspondence distance. It names the key, in
// its file, and asks for smaller voxels; the scenario's run folder is not kept.
TEST(ToolsOdometry, SourceVoxelsTooLargeForTheScansAreNamedAtTheirKey) {
  const fs::path dir = test::scratch_dir("odometry-huge-voxels");
  const fs::path sc = test::source_dir() / "scenarios" / "ci" / "odometry_sim_campus.yaml";
  write(dir / "huge.yaml", "include: " + sc.string() +
                               "\nodometry:\n  registration:\n    source_voxel_m: 100\n"
                               "  methods: [dae+plane-icp]\n");
  const auto v = test::run_command(exe() + " -q validate " + q(dir / "huge.yaml"));
  EXPECT_EQ(v.exit_code, 0) << v.err;
  const auto r =
      test::run_command(exe() + " -q run " + q(dir / "huge.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("huge.yaml:4:21: dae+plane-icp: odometry.registration.source_voxel_m = 100 "
                       "leaves 8 of the "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("give a smaller source_voxel_m (0 keeps every point)"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("give a closer initial guess"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(only_subfolder(dir / "runs") / "odometry-sim-campus"));
}

// A correspondence distance too short for the scans' motion named the method and the estimator's
// own option, not the scenario's key. It names the key, in its file.
TEST(ToolsOdometry, ACorrespondenceDistanceTooShortIsNamedAtItsKey) {
  const fs::path dir = test::scratch_dir("odometry-short-distance");
  fs::create_directories(dir / "velodyne");
  std::vector<geom::Pose> poses;
  for (int k = 0; k < 2; ++k) {
    // A floor and a wall, the second scan 0.55 m farther along x than the first.
    PointCloud cloud;
    for (int i = 0; i < 10; ++i) {
      for (int j = 0; j < 10; ++j) {
        cloud.push_back(Eigen::Vector3f(2.0f + 0.2f * i + 0.55f * k, 0.2f * j, -1.0f));
        cloud.push_back(Eigen::Vector3f(6.0f + 0.55f * k, 0.2f * i, -1.0f + 0.2f * j));
      }
    }
    io::write_kitti_scan(dir / "velodyne" / ("00000" + std::to_string(k) + ".bin"), cloud);
    poses.push_back(geom::Pose::Identity());
  }
  io::write_kitti_poses(dir / "poses.txt", poses);
  write(dir / "calib.txt", "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n");
  write(dir / "short.yaml",
        "name: kitti-short\nrunner: odometry\nodometry:\n  source:\n    kind: kitti\n"
        "    kitti:\n      velodyne_dir: velodyne\n      poses: poses.txt\n"
        "      calib: calib.txt\n  protocol: sequential\n  methods: [plane-icp]\n"
        "  registration:\n    max_correspondence_m: 0.01\n");
  const auto r =
      test::run_command(exe() + " -q run " + q(dir / "short.yaml") + " --out " + q(dir / "runs"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("short.yaml:13:27: plane-icp: odometry.registration.max_correspondence_m = "
                       "0.01 m leaves only 0 of 32 source points with a target point in "
                       "iteration 0 (need at least 6): give a closer initial guess or a larger "
                       "distance"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(only_subfolder(dir / "runs") / "kitti-short"));
}

}  // namespace
}  // namespace sb
