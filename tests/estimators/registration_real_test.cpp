// The registration methods on real scans: KITTI sequence 07 (HDL-64E, 0.1 s apart) and the
// libpointmatcher car pair, against their ground truth.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/io/csv.hpp"
#include "core/io/kitti.hpp"
#include "core/metrics/pose_error.hpp"
#include "estimators/lidar/registration/registration.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::est {
namespace {

const std::filesystem::path kSeq07 = sb::test::real_data_dir() / "kitti_seq07";
const std::filesystem::path kCar = sb::test::real_data_dir() / "libpointmatcher_car";

PointCloud scan(int index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%010d.bin", index);
  return io::read_kitti_scan(kSeq07 / name);
}

// T_ij of gt_relative_velo.txt ("i j" then 12 numbers): p_i = T_ij p_j.
geom::Pose kitti_truth(int i, int j) {
  std::ifstream in(kSeq07 / "gt_relative_velo.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    int a = -1, b = -1;
    double m[12];
    s >> a >> b;
    for (double& v : m) s >> v;
    if (s && a == i && b == j) return geom::Pose(geom::from_3x4(m));
  }
  ADD_FAILURE() << "no ground truth for pair " << i << " " << j;
  return geom::Pose::Identity();
}

// Keeps every 4th point of the target (the test budget); the source is voxelised by the preset.
// On full targets the errors are about the same (bench/registration_bench.cpp).
PointCloud every_fourth(const PointCloud& c) {
  PointCloud out;
  for (std::size_t i = 0; i < c.size(); i += 4) out.push_back(c.xyz[i]);
  return out;
}

TEST(EstimatorsRegistrationReal, KittiPairsWithinThreeCentimetresAndATenthOfADegree) {
  const PointCloud s0 = scan(0), s1 = scan(1), s2 = scan(2);
  struct Case {
    const PointCloud* target;  // scan i
    const PointCloud* source;  // scan j
    int i, j;
  };
  const geom::Pose t01 = kitti_truth(0, 1);
  for (const Case& c : {Case{&s0, &s1, 0, 1}, Case{&s1, &s2, 1, 2}}) {
    const geom::Pose truth = kitti_truth(c.i, c.j);
    const PointCloud target = every_fourth(*c.target);
    for (const std::string& method : {std::string("plane-icp"), std::string("irls-icp")}) {
      // Identity guess, and for the second pair the constant-velocity guess (the previous motion).
      for (const geom::Pose& guess : {geom::Pose(geom::Pose::Identity()), t01}) {
        if (c.i == 0 && !guess.isApprox(geom::Pose::Identity())) continue;
        const RegistrationResult r =
            register_clouds(*c.source, target, registration_preset(method), guess);
        const metrics::PoseError e = metrics::pose_error(r.transform, truth);
        EXPECT_LT(e.translation_m, 0.03) << method << " " << c.i << "-" << c.j;
        EXPECT_LT(e.rotation_deg, 0.1) << method << " " << c.i << "-" << c.j;
        std::printf(
            "[ kitti %d<-%d %-9s %s ] dt = %.2f cm  dR = %.4f deg  iterations %d  %.0f ms\n", c.i,
            c.j, method.c_str(), guess.isApprox(geom::Pose::Identity()) ? "identity" : "const-vel",
            100 * e.translation_m, e.rotation_deg, r.iterations, 1e3 * r.time_s);
      }
    }
  }
}

// gT of carCloudList.csv for car_cloud401.csv: p400 = gT p401.
geom::Pose car_truth() {
  const io::CsvTable t = io::read_csv(kCar / "carCloudList.csv");
  const std::size_t reading = t.column("reading");
  for (std::size_t r = 0; r < t.row_count(); ++r) {
    if (t.rows[r][reading] != "car_cloud401.csv") continue;
    Eigen::Matrix4d m;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        m(a, b) = t.number(r, t.column("gT" + std::to_string(a) + std::to_string(b)));
    geom::Pose T = geom::Pose::Identity();
    T.linear() = geom::orthonormalize(m.topLeftCorner<3, 3>());
    T.translation() = m.topRightCorner<3, 1>();
    return T;
  }
  ADD_FAILURE() << "car_cloud401.csv not in carCloudList.csv";
  return geom::Pose::Identity();
}

TEST(EstimatorsRegistrationReal, CarPairFromIdentity) {
  const PointCloud target = io::read_point_cloud_text(kCar / "car_cloud400.csv");
  const PointCloud source = io::read_point_cloud_text(kCar / "car_cloud401.csv");
  const geom::Pose truth = car_truth();
  const metrics::PoseError start = metrics::pose_error(geom::Pose::Identity(), truth);
  EXPECT_NEAR(start.translation_m, 0.20, 0.01);
  EXPECT_NEAR(start.rotation_deg, 14.5, 0.2);
  // Plane-ICP from identity: with the preset's 1 m correspondence distance the parts of the room
  // seen in only one cloud pull it to 3.3 cm / 0.22 deg; 0.3 m rejects them. IRLS-ICP needs no
  // change: its kernel does that rejection.
  RegistrationOptions plane = registration_preset("plane-icp");
  plane.source_voxel_m = 0.05;  // a 25k-point indoor cloud a few metres across
  plane.max_correspondence_distance_m = 0.3;
  plane.max_iterations = 100;
  RegistrationOptions irls = registration_preset("irls-icp");
  irls.source_voxel_m = 0.05;
  for (const auto& [name, o] :
       {std::pair{std::string("plane-icp"), plane}, std::pair{std::string("irls-icp"), irls}}) {
    const RegistrationResult r = register_clouds(source, target, o);
    const metrics::PoseError e = metrics::pose_error(r.transform, truth);
    std::printf("[ car 400<-401 %-9s identity ] dt = %.2f cm  dR = %.4f deg  iterations %d\n",
                name.c_str(), 100 * e.translation_m, e.rotation_deg, r.iterations);
    EXPECT_LT(e.translation_m, 0.03) << name;
    EXPECT_LT(e.rotation_deg, 0.2) << name;
    EXPECT_TRUE(r.converged) << name;
  }
}

}  // namespace
}  // namespace sb::est
