// The generated-dataset layout read back by the readers of core/io.
#include "tools/generate/dataset_writer.hpp"

#include <gtest/gtest.h>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
#include "core/types/point_label.hpp"
#include "tests/support/test_paths.hpp"
#include "tools/generate/manifest.hpp"

namespace sb::tools {
namespace {

geom::Pose pose(double yaw_deg, double x, double y, double z) {
  geom::Pose p = geom::Pose::Identity();
  p.linear() = geom::from_euler_rpy(0.01, -0.02, geom::deg2rad(yaw_deg));
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

Scan scan(std::size_t k) {
  Scan s;
  s.index = k;
  s.stamp_s = 0.1 * static_cast<double>(k);
  for (int i = 0; i < 50; ++i) {
    s.cloud.push_back(Eigen::Vector3f(1.0f + i, 0.5f * k, -1.5f), 0.01f * i, 1e-4f * i,
                      static_cast<std::uint16_t>(i % 32), encode_label(6, i % 3 == 0 ? -1 : 4));
  }
  return s;
}

TEST(ToolsDatasetWriter, KittiLayoutReadsBackThroughCoreIo) {
  const auto dir = test::scratch_dir("dataset-writer");
  DatasetOptions options;
  options.tr = default_velo_to_cam();
  options.ply = true;
  options.nclt = true;
  DatasetWriter w(dir, options);
  const std::vector<geom::Pose> lidar = {pose(5, 10, 20, 1), pose(15, 12, 21, 1.1),
                                         pose(30, 14, 23, 1.2)};
  for (std::size_t k = 0; k < lidar.size(); ++k) w.add(scan(k), lidar[k]);
  w.finish();

  // Scans, labels, timestamps, PLY.
  const PointCloud c = io::read_kitti_scan(dir / "velodyne" / "000002.bin");
  ASSERT_EQ(c.size(), 50u);
  EXPECT_FLOAT_EQ(c.xyz[3].x(), 4.0f);
  EXPECT_FLOAT_EQ(c.xyz[3].y(), 1.0f);
  EXPECT_FLOAT_EQ(c.intensity[3], 0.03f);
  const std::string labels = io::read_file(dir / "labels" / "000002.label");
  ASSERT_EQ(labels.size(), 200u);
  std::uint32_t l1 = 0;
  for (int b = 0; b < 4; ++b)
    l1 |= static_cast<std::uint32_t>(static_cast<unsigned char>(labels[4 + b])) << (8 * b);
  EXPECT_EQ(label_class(static_cast<std::int32_t>(l1)), 6);
  EXPECT_EQ(label_object(static_cast<std::int32_t>(l1)), 4);
  const auto times = io::read_npy(dir / "timestamps" / "000002.npy").values<float>();
  EXPECT_FLOAT_EQ(times[10], 1e-3f);
  const PointCloud ply = io::read_ply(dir / "ply" / "000001.ply");
  EXPECT_EQ(ply.label, scan(1).cloud.label);
  EXPECT_EQ(ply.ring, scan(1).cloud.ring);

  // Camera-frame poses with calib Tr give back the LIDAR motion relative to frame 0.
  const Trajectory cam = io::read_kitti_trajectory(dir / "poses.txt", dir / "times.txt");
  const Trajectory lid = cam.conjugated(io::read_kitti_calib(dir / "calib.txt").velo_to_cam());
  ASSERT_EQ(lid.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const geom::Pose expected = geom::between(lidar[0], lidar[k]);
    EXPECT_LT((lid.poses[k].matrix() - expected.matrix()).norm(), 1e-8) << k;
  }
  EXPECT_DOUBLE_EQ(cam.stamps_s[2], 0.2);
  EXPECT_LT(cam.poses[0].translation().norm(), 1e-12);

  // NCLT layout: z-down points and a north-east-down ground truth.
  const Trajectory gt = io::read_nclt_ground_truth(dir / "nclt" / "ground_truth.csv");
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_NEAR(gt.poses[1].translation().x(), 21.0, 1e-6);  // north = our y
  EXPECT_NEAR(gt.poses[1].translation().y(), 12.0, 1e-6);  // east = our x
  EXPECT_NEAR(gt.poses[1].translation().z(), -1.1, 1e-6);  // down = -up
  std::size_t sync_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "nclt" / "velodyne_sync")) {
    const PointCloud s = io::read_nclt_sync_scan(e.path());
    EXPECT_NEAR(s.xyz[0].z(), 1.5f, 0.005f);  // -1.5 m up is +1.5 m down
    ++sync_files;
  }
  EXPECT_EQ(sync_files, 3u);
}

TEST(ToolsManifest, ListsEveryFileWithItsSha256) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const auto dir = test::scratch_dir("manifest");
  io::write_file_atomic(dir / "b" / "x.txt", "abc");
  io::write_file_atomic(dir / "a.txt", "");
  const auto m = make_manifest(dir, {{"seed", 3}});
  EXPECT_EQ(m["seed"], 3);
  ASSERT_EQ(m["files"].size(), 2u);
  EXPECT_EQ(m["files"][0]["path"], "a.txt");
  EXPECT_EQ(m["files"][1]["path"], "b/x.txt");
  EXPECT_EQ(m["files"][1]["bytes"], 3);
  EXPECT_EQ(m["files"][1]["sha256"],
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_TRUE(library_versions().contains("embree"));
}

}  // namespace
}  // namespace sb::tools
