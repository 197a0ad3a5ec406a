// `statebench convert`: real clouds through every writer and back, and the bad inputs of the
// foundation issue, each an exit code 2 naming the file and the byte offset or line, with no
// output left behind.
#include <gtest/gtest.h>

#include <fstream>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "tests/support/test_paths.hpp"

namespace sb {
namespace {

std::string exe() { return "'" + test::statebench_exe().string() + "'"; }
std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

test::CommandResult convert(const std::filesystem::path& in, const std::filesystem::path& out,
                            const std::string& extra = "") {
  return test::run_command(exe() + " convert " + q(in) + " " + q(out) + extra);
}

void expect_nothing_written(const std::filesystem::path& out) {
  EXPECT_FALSE(std::filesystem::exists(out)) << out;
  EXPECT_FALSE(std::filesystem::exists(out.string() + ".partial")) << out;
}

TEST(CliConvert, KittiScanThroughPlyPcdTextAndBackIsByteExact) {
  const auto dir = test::scratch_dir("convert-roundtrip");
  const auto scan = test::real_data_dir() / "kitti_seq07" / "0000000000.bin";
  auto r = convert(scan, dir / "a.ply");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("122626 points"), std::string::npos) << r.out;
  ASSERT_EQ(convert(dir / "a.ply", dir / "b.pcd").exit_code, 0);
  ASSERT_EQ(convert(dir / "b.pcd", dir / "c.pcd", " --ascii").exit_code, 0);
  ASSERT_EQ(convert(dir / "c.pcd", dir / "d.csv").exit_code, 0);
  ASSERT_EQ(convert(dir / "d.csv", dir / "e.npy").exit_code, 0);
  r = convert(dir / "e.npy", dir / "f.bin");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(io::read_file(dir / "f.bin"), io::read_file(scan));
}

TEST(CliConvert, TruncatedKittiScanNamesTheByteOffset) {
  const auto dir = test::scratch_dir("convert-kitti-truncated");
  const std::string bytes = io::read_file(test::real_data_dir() / "kitti_seq07" / "0000000000.bin");
  std::ofstream(dir / "cut.bin", std::ios::binary) << bytes.substr(0, 16 * 1000 + 7);
  const auto r = convert(dir / "cut.bin", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cut.bin: byte 16000:"), std::string::npos) << r.err;
  expect_nothing_written(dir / "out.ply");
}

TEST(CliConvert, NcltPacketWithBadMagicNamesThePacketOffset) {
  const auto dir = test::scratch_dir("convert-nclt-magic");
  std::vector<io::NcltPacket> packets(2);
  for (std::size_t k = 0; k < packets.size(); ++k) {
    packets[k].utime = 1000000 + 100000 * k;
    packets[k].cloud.push_back(Eigen::Vector3f(1.0f, 2.0f, -3.0f), 10.0f, 0.0f, 5);
    packets[k].cloud.push_back(Eigen::Vector3f(4.0f, 0.5f, 1.0f), 20.0f, 0.0f, 6);
  }
  io::write_nclt_hits(dir / "hits.bin", packets);
  std::string bytes = io::read_file(dir / "hits.bin");
  // The second packet starts after the first one's 24-byte header and 2 records of 8 bytes.
  bytes[40] = 0x00;
  std::ofstream(dir / "bad.bin", std::ios::binary) << bytes;
  const auto ok = convert(dir / "hits.bin", dir / "ok.ply", " --from nclt-hits");
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("4 points"), std::string::npos) << ok.out;
  const auto r = convert(dir / "bad.bin", dir / "out.ply", " --from nclt-hits");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.bin: byte 40: bad packet magic"), std::string::npos) << r.err;
  expect_nothing_written(dir / "out.ply");
}

TEST(CliConvert, PlyHeaderThatLiesAboutItsVertexCount) {
  const auto dir = test::scratch_dir("convert-ply-lie");
  std::ofstream(dir / "lie.ply", std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
      << "property float x\nproperty float y\nproperty float z\nend_header\n"
      << std::string(24, '\0');
  const auto r = convert(dir / "lie.ply", dir / "out.pcd");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("lie.ply: byte "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("declares 1000000000 vertices"), std::string::npos) << r.err;
  expect_nothing_written(dir / "out.pcd");
}

TEST(CliConvert, PcdWithUnknownFieldTypeNamesTheLine) {
  const auto dir = test::scratch_dir("convert-pcd-type");
  std::ofstream(dir / "bad.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F Q F\n"
                                 << "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  const auto r = convert(dir / "bad.pcd", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.pcd:4:8: expected a TYPE"), std::string::npos) << r.err;
  expect_nothing_written(dir / "out.ply");
}

TEST(CliConvert, RefusesToOverwriteAndUnknownExtensionIsUsageError) {
  const auto dir = test::scratch_dir("convert-overwrite");
  std::ofstream(dir / "mine.ply") << "precious";
  const auto bunny = test::real_data_dir() / "pcl_bunny" / "bun0.pcd";
  auto r = convert(bunny, dir / "mine.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("exists; pass --force"), std::string::npos) << r.err;
  EXPECT_EQ(io::read_file(dir / "mine.ply"), "precious");
  r = convert(bunny, dir / "mine.ply", " --force");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("397 points"), std::string::npos) << r.out;
  r = convert(bunny, dir / "out.xyz");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cannot tell the format of"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sb
