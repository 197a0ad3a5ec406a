#include <gtest/gtest.h>

#include <cstdlib>

#include "sim/world/mesh_io.hpp"
#include "sim/world/models.hpp"
#include "sim/world/shapes.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::sim::models {
namespace {

// The committed meshes are exactly what the functions make (save_obj keeps floats exact).
// Regenerate them with:
//   STATEBENCH_WRITE_MESHES=1 build/tests/statebench_sim_tests --gtest_filter='SimWorldModels.*'
TEST(SimWorldModels, CommittedMeshesEqualTheFunctions) {
  const auto dir = test::source_dir() / "models" / "meshes";
  if (std::getenv("STATEBENCH_WRITE_MESHES")) write_model_meshes(dir);
  std::uintmax_t bytes = 0;
  for (const auto& name : model_names()) {
    const auto path = dir / (name + ".obj");
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    bytes += std::filesystem::file_size(path);
    const Mesh file = load_obj(path), made = model(name);
    ASSERT_EQ(file.vertices.size(), made.vertices.size()) << name;
    ASSERT_EQ(file.triangles.size(), made.triangles.size()) << name;
    for (std::size_t i = 0; i < made.vertices.size(); ++i) {
      ASSERT_EQ(file.vertices[i], made.vertices[i]) << name << " vertex " << i;
    }
    for (std::size_t i = 0; i < made.triangles.size(); ++i) {
      ASSERT_EQ(file.triangles[i], made.triangles[i]) << name << " triangle " << i;
    }
  }
  EXPECT_LT(bytes, 200u * 1024u);
}

TEST(SimWorldModels, SizesAreThoseTheHeaderPromises) {
  const auto expect_box = [](const Mesh& m, Eigen::Vector3f lo, Eigen::Vector3f hi, float tol) {
    const auto [a, b] = bounds(m);
    EXPECT_TRUE(a.isApprox(lo, tol) || (a - lo).norm() < tol) << a.transpose();
    EXPECT_LT((b - hi).norm(), tol) << b.transpose();
  };
  expect_box(car(), {-2.25f, -0.91f, 0.0f}, {2.25f, 0.91f, 1.505f}, 0.02f);
  expect_box(pedestrian(), {-0.13f, -0.31f, 0.0f}, {0.13f, 0.31f, 1.75f}, 0.03f);
  expect_box(light_pole(), {-0.08f, -0.125f, 0.0f}, {1.65f, 0.125f, 6.0f}, 0.02f);
  expect_box(tree_crown(), {-2.5f, -2.5f, 0.0f}, {2.5f, 2.5f, 5.0f}, 1e-4f);
  EXPECT_NEAR(bounds(bench()).second.z(), 0.855f, 1e-4f);
  EXPECT_NEAR(bounds(tree_trunk()).second.z(), 3.0f, 1e-6f);
  for (const auto& name : model_names()) {
    EXPECT_NEAR(bounds(model(name)).first.z(), 0.0f, 0.03f) << name << " stands on z = 0";
    EXPECT_GT(signed_volume(model(name)), 0.0) << name;
  }
  EXPECT_THROW(model("unicorn"), std::invalid_argument);
}

}  // namespace
}  // namespace sb::sim::models
