// `statebench generate`: a simulated dataset read back by core/io, its manifest, reproducibility,
// and the bad inputs that must stop it before any simulation starts.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <utility>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
#include "core/types/point_label.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/generate/manifest.hpp"

namespace sb {
namespace {

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

std::filesystem::path small_scenario(const std::filesystem::path& dir,
                                     const std::string& extra = "") {
  const auto base = test::source_dir() / "scenarios" / "ci" / "lidar_hdl32e_campus.yaml";
  std::ofstream(dir / "s.yaml") << "include: " << base.string() << "\n"
                                << "lidar:\n  sweeps: 2\n  options:\n    firing_stride: 4\n"
                                << extra;
  return dir / "s.yaml";
}

TEST(CliGenerate, WritesTheKittiLayoutWithAManifest) {
  const auto dir = test::scratch_dir("generate");
  const auto r = test::run_command(exe() + " generate " + q(small_scenario(dir)) + " --out " +
                                   q(dir / "data") + " --ply --nclt --figures");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("generated 2 sweeps"), std::string::npos) << r.out;
  const auto data = dir / "data";
  EXPECT_FALSE(std::filesystem::exists(dir / "data.partial"));

  const PointCloud scan = io::read_kitti_scan(data / "velodyne" / "000001.bin");
  EXPECT_GT(scan.size(), 5000u);
  const PointCloud ply = io::read_ply(data / "ply" / "000001.ply");
  ASSERT_EQ(ply.size(), scan.size());
  std::size_t noise = 0;
  for (auto l : ply.label) noise += label_is_noise(l) ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(noise) / static_cast<double>(ply.size()), 0.15 / 1.15, 0.01);
  const auto times = io::read_npy(data / "timestamps" / "000001.npy").values<float>();
  ASSERT_EQ(times.size(), scan.size());
  EXPECT_EQ(io::read_file(data / "labels" / "000001.label").size(), 4 * scan.size());
  const Trajectory cam = io::read_kitti_trajectory(data / "poses.txt", data / "times.txt");
  ASSERT_EQ(cam.size(), 2u);
  // Two sweeps 0.1 s apart at 2.5 m/s: 0.25 m between them.
  EXPECT_NEAR(cam.poses[1].translation().norm(), 0.25, 0.05);
  EXPECT_TRUE(std::filesystem::exists(data / "figures" / "000000_top_down.png"));
  EXPECT_TRUE(std::filesystem::exists(data / "nclt" / "ground_truth.csv"));

  const auto manifest = nlohmann::json::parse(io::read_file(data / "manifest.json"));
  EXPECT_EQ(manifest["seed"], 11);
  EXPECT_EQ(manifest["sweeps"], 2);
  bool found = false;
  for (const auto& f : manifest["files"]) {
    EXPECT_EQ(f["sha256"], tools::sha256_file(data / f["path"].get<std::string>()));
    found = found || f["path"] == "velodyne/000001.bin";
  }
  EXPECT_TRUE(found);
}

TEST(CliGenerate, SameScenarioSameBytesAndNoOverwrite) {
  const auto dir = test::scratch_dir("generate-repro");
  const std::string cmd = exe() + " generate " + q(small_scenario(dir)) + " --out ";
  ASSERT_EQ(test::run_command(cmd + q(dir / "a")).exit_code, 0);
  ASSERT_EQ(test::run_command(cmd + q(dir / "b")).exit_code, 0);
  EXPECT_EQ(io::read_file(dir / "a" / "manifest.json"), io::read_file(dir / "b" / "manifest.json"));
  // `--seed` in place of the file's seed makes the dataset of a file with that seed.
  std::ofstream(dir / "s12.yaml") << "include: s.yaml\nseed: 12\n";
  ASSERT_EQ(test::run_command(cmd + q(dir / "c") + " --seed 12").exit_code, 0);
  ASSERT_EQ(test::run_command(exe() + " generate " + q(dir / "s12.yaml") + " --out " + q(dir / "d"))
                .exit_code,
            0);
  const std::string c = io::read_file(dir / "c" / "manifest.json");
  EXPECT_EQ(c, io::read_file(dir / "d" / "manifest.json"));
  EXPECT_NE(c, io::read_file(dir / "a" / "manifest.json"));
  EXPECT_EQ(nlohmann::json::parse(c)["seed"], 12);
  // So does `--set seed=12`, and the manifest's scenario hash covers what --set changed.
  ASSERT_EQ(test::run_command(cmd + q(dir / "e") + " --set seed=12").exit_code, 0);
  EXPECT_EQ(io::read_file(dir / "e" / "manifest.json"), c);
  const auto r = test::run_command(cmd + q(dir / "a"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists; statebench does not overwrite datasets"), std::string::npos)
      << r.err;
}

// An --out that is a symbolic link to nothing is in the way: generate refused it only at the
// last rename, after every sweep was made, and kept OUT.partial that no --resume could finish.
// generate and merge now refuse it before any work, and leave it as it is.
TEST(CliGenerate, AnOutputThatIsALinkToNothingIsRefusedUpFront) {
  const auto dir = test::scratch_dir("generate-dangling");
  std::filesystem::create_symlink(dir / "elsewhere", dir / "link");
  const std::string cmd =
      exe() + " generate " + q(small_scenario(dir)) + " --out " + q(dir / "link");
  auto r = test::run_command(cmd);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "link").string() +
                       " exists; statebench does not overwrite datasets"),
            std::string::npos)
      << r.err;
  r = test::run_command(cmd + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "link").string() + " is not a dataset that generate made"),
            std::string::npos)
      << r.err;
  r = test::run_command(exe() + " merge " + q(dir / "shard-0") + " --out " + q(dir / "link"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--out " + (dir / "link").string() + " exists; merge writes a new folder"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "link.partial"));
  EXPECT_EQ(std::filesystem::read_symlink(dir / "link"), dir / "elsewhere");
}

TEST(CliGenerate, BadInputStopsAtValidation) {
  const auto dir = test::scratch_dir("generate-bad");
  // An unknown sensor.
  auto r = test::run_command(exe() + " validate " + q(small_scenario(dir, "  sensor: hdl65e\n")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("s.yaml:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hdl64e_s2"), std::string::npos) << r.err;  // the known names
  // A missing and a malformed mesh file.
  std::ofstream(dir / "broken.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n";
  for (const char* mesh : {"nothere.obj", "broken.obj"}) {
    std::ofstream(dir / "m.yaml") << "include: s.yaml\nobjects:\n  - mesh: " << mesh << "\n";
    small_scenario(dir);
    r = test::run_command(exe() + " generate " + q(dir / "m.yaml") + " --out " + q(dir / "out"));
    EXPECT_EQ(r.exit_code, 2) << mesh;
    EXPECT_NE(r.err.find("m.yaml:3:11: mesh of this object"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    EXPECT_FALSE(std::filesystem::exists(dir / "out.partial"));
  }
  // A mount outside any sane range, one waypoint, a negative speed.
  const std::pair<std::string, std::string> cases[] = {
      {"  mount_xyz_m: [0, 0, 25]\n", "'lidar.mount_xyz_m' = 25 is out of range [-10, 10]"},
      {"platform:\n  waypoints:\n    - {x_m: 0, y_m: 0}\n", "waypoint"},
      {"platform:\n  waypoints:\n    - {x_m: 0, y_m: 0, speed_mps: -1}\n    - {x_m: 5, y_m: 0}\n",
       "'platform.waypoints[0].speed_mps' = -1 is out of range"}};
  for (const auto& [extra, message] : cases) {
    r = test::run_command(exe() + " validate " + q(small_scenario(dir, extra)));
    EXPECT_EQ(r.exit_code, 2) << extra;
    EXPECT_NE(r.err.find("s.yaml:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
}

// A campus whose lowest building is taller than its highest is refused at the key by validate,
// run and generate alike (it was an internal error once the world was being built).
TEST(CliGenerate, CampusBuildingHeightsOutOfOrderAreRefusedAtTheKey) {
  const auto dir = test::scratch_dir("generate-building-heights");
  const auto sc = test::source_dir() / "scenarios" / "ci" / "lidar_hdl32e_campus.yaml";
  const std::string set = " --set world.campus.building_height_min_m=30";
  for (const std::string& command :
       {" validate " + q(sc), " run " + q(sc) + " --out " + q(dir / "runs"),
        " generate " + q(sc) + " --out " + q(dir / "data")}) {
    const auto r = test::run_command(exe() + " -q" + command + set);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("--set world.campus.building_height_min_m:1:1: "
                         "world.campus.building_height_min_m 30 is above building_height_max_m 20"),
              std::string::npos)
        << command << ": " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "runs"));
  EXPECT_FALSE(std::filesystem::exists(dir / "data"));
  const auto r = test::run_command(exe() + " -q validate " + q(sc) +
                                   " --set world.campus.building_height_min_m=20");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace sb
