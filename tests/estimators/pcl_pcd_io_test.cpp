// Our PCD reader and writer against PCL's own (pcl::io): clouds PCL writes with
// DATA binary_compressed read back to the bit, and our compressed files load in PCL with the same
// values. The only test that includes PCL's io headers; core never does.
#include <gtest/gtest.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "core/io/pcd.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

std::uint32_t bits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  return b;
}

// Whether point i of ours holds PCL's point's coordinates to the bit (NaN and -0 included).
template <typename PclPoint>
bool same_xyz(const PointCloud& ours, std::size_t i, const PclPoint& p) {
  return bits(ours.xyz[i].x()) == bits(p.x) && bits(ours.xyz[i].y()) == bits(p.y) &&
         bits(ours.xyz[i].z()) == bits(p.z);
}

// Values with full mantissas, negative zero and a NaN point, as organised clouds hold them.
float value(int i, int k) {
  if (i == 3) return k == 3 ? 7.0f : std::numeric_limits<float>::quiet_NaN();
  if (i == 4 && k == 1) return -0.0f;
  return static_cast<float>(std::sin(0.37 * i + 1.1 * k) * 97.0);
}

TEST(PclPcdIo, CompressedXyziFromPclReadsBackToTheBit) {
  const auto path = test::scratch_dir("pcl-pcd-xyzi") / "pcl.pcd";
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int i = 0; i < 1000; ++i) {
    pcl::PointXYZI p;
    p.x = value(i, 0);
    p.y = value(i, 1);
    p.z = value(i, 2);
    p.intensity = value(i, 3);
    cloud.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path.string(), cloud), 0);
  const PointCloud ours = io::read_pcd(path);
  ASSERT_EQ(ours.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_TRUE(same_xyz(ours, i, cloud[i])) << "point " << i;
    ASSERT_EQ(bits(ours.intensity[i]), bits(cloud[i].intensity)) << "point " << i;
    ASSERT_EQ(ours.label[i], -1);
  }
}

TEST(PclPcdIo, CompressedXyzRgbNormalFromPclSkipsTheExtraFields) {
  const auto path = test::scratch_dir("pcl-pcd-rgbn") / "pcl.pcd";
  pcl::PointCloud<pcl::PointXYZRGBNormal> cloud;
  for (int i = 0; i < 300; ++i) {
    pcl::PointXYZRGBNormal p;
    p.x = value(i, 0);
    p.y = value(i, 1);
    p.z = value(i, 2);
    p.r = static_cast<std::uint8_t>(i);
    p.g = 200;
    p.b = 7;
    p.normal_x = value(i, 4);
    p.normal_y = value(i, 5);
    p.normal_z = value(i, 6);
    p.curvature = 0.25f;
    cloud.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path.string(), cloud), 0);
  const PointCloud ours = io::read_pcd(path);
  ASSERT_EQ(ours.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_TRUE(same_xyz(ours, i, cloud[i])) << "point " << i;
    ASSERT_EQ(ours.intensity[i], 0.0f) << "point " << i;  // rgb is not an intensity
    ASSERT_EQ(ours.time_s[i], 0.0f) << "point " << i;
  }
}

// PCL's writers of PCLPointCloud2 (pcl_ros, the pcl_* converters) keep `_` padding fields in the
// header and pad the file with zero bytes after the data.
TEST(PclPcdIo, PaddedPclPointCloud2FilesFromPclRead) {
  const auto dir = test::scratch_dir("pcl-pcd-blob");
  pcl::PCLPointCloud2 blob;
  const auto add = [&](const char* name, std::uint8_t type, std::uint32_t count) {
    pcl::PCLPointField f;
    f.name = name;
    f.datatype = type;
    f.count = count;
    f.offset = blob.point_step;
    blob.point_step += count * pcl::getFieldSize(type);
    blob.fields.push_back(f);
  };
  add("x", pcl::PCLPointField::FLOAT32, 1);
  add("y", pcl::PCLPointField::FLOAT32, 1);
  add("z", pcl::PCLPointField::FLOAT32, 1);
  add("_", pcl::PCLPointField::FLOAT32, 1);
  add("intensity", pcl::PCLPointField::FLOAT32, 1);
  add("_", pcl::PCLPointField::UINT8, 3);
  blob.width = 50;
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.data.assign(blob.row_step, 0x5a);
  for (std::uint32_t i = 0; i < blob.width; ++i) {
    for (int k : {0, 1, 2, 4}) {
      const float v = value(static_cast<int>(i), k);
      std::memcpy(blob.data.data() + i * blob.point_step + blob.fields[k].offset, &v, 4);
    }
  }
  pcl::PCDWriter writer;
  ASSERT_EQ(writer.writeBinary((dir / "b.pcd").string(), blob), 0);
  ASSERT_EQ(writer.writeBinaryCompressed((dir / "c.pcd").string(), blob), 0);
  for (const char* name : {"b.pcd", "c.pcd"}) {
    const PointCloud ours = io::read_pcd(dir / name);
    ASSERT_EQ(ours.size(), 50u) << name;
    for (std::size_t i = 0; i < ours.size(); ++i) {
      const int n = static_cast<int>(i);
      ASSERT_EQ(bits(ours.xyz[i].x()), bits(value(n, 0))) << name << " point " << i;
      ASSERT_EQ(bits(ours.xyz[i].z()), bits(value(n, 2))) << name << " point " << i;
      ASSERT_EQ(bits(ours.intensity[i]), bits(value(n, 4))) << name << " point " << i;
    }
  }
}

// A field of a cloud PCL read, as T, from its bytes.
template <class T>
T field_of(const pcl::PCLPointCloud2& c, std::size_t i, const std::string& name) {
  for (const auto& f : c.fields) {
    if (f.name != name) continue;
    T v;
    std::memcpy(&v, c.data.data() + i * c.point_step + f.offset, sizeof(T));
    return v;
  }
  ADD_FAILURE() << "PCL read no field " << name;
  return T{};
}

TEST(PclPcdIo, OurCompressedFileLoadsInPclWithTheSameValues) {
  const auto path = test::scratch_dir("pcl-pcd-ours") / "ours.pcd";
  PointCloud cloud;
  for (int i = 0; i < 777; ++i) {
    cloud.push_back(Eigen::Vector3f(value(i, 0), value(i, 1), value(i, 2)), value(i, 3),
                    1e-4f * static_cast<float>(i), static_cast<std::uint16_t>(i % 128), i % 5 - 1);
  }
  io::write_pcd(path, cloud, io::PcdEncoding::binary_compressed);
  pcl::PCLPointCloud2 blob;
  ASSERT_EQ(pcl::io::loadPCDFile(path.string(), blob), 0);
  ASSERT_EQ(blob.width * blob.height, cloud.size());
  pcl::PointCloud<pcl::PointXYZI> xyzi;
  pcl::fromPCLPointCloud2(blob, xyzi);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    ASSERT_EQ(bits(xyzi[i].x), bits(cloud.xyz[i].x())) << "point " << i;
    ASSERT_EQ(bits(xyzi[i].y), bits(cloud.xyz[i].y())) << "point " << i;
    ASSERT_EQ(bits(xyzi[i].z), bits(cloud.xyz[i].z())) << "point " << i;
    ASSERT_EQ(bits(xyzi[i].intensity), bits(cloud.intensity[i])) << "point " << i;
    ASSERT_EQ(field_of<float>(blob, i, "time"), cloud.time_s[i]) << "point " << i;
    ASSERT_EQ(field_of<std::uint16_t>(blob, i, "ring"), cloud.ring[i]) << "point " << i;
    ASSERT_EQ(field_of<std::int32_t>(blob, i, "label"), cloud.label[i]) << "point " << i;
  }
}

}  // namespace
}  // namespace sb
