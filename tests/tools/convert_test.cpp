// `statebench convert`: real clouds through every writer and back, and the bad inputs of the
// foundation issue, each an exit code 2 naming the file and the byte offset or line, with no
// output left behind.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdint>
#include <fstream>
#include <vector>

#include "core/io/atomic_file.hpp"
#include "core/io/kitti.hpp"
#include "core/io/nclt.hpp"
#include "core/io/npy.hpp"
#include "core/io/ply.hpp"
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
  ASSERT_EQ(convert(dir / "c.pcd", dir / "c2.pcd", " --compressed").exit_code, 0);
  EXPECT_NE(io::read_file(dir / "c2.pcd").find("\nDATA binary_compressed\n"), std::string::npos);
  ASSERT_EQ(convert(dir / "c2.pcd", dir / "d.csv").exit_code, 0);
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

TEST(CliConvert, NcltPacketBeforeTheFirstGetsANegativeTime) {
  const auto dir = test::scratch_dir("convert-nclt-order");
  // The second packet is stamped 0.5 s before the first: an unsigned difference once made that
  // about 1.8e13 s.
  std::vector<io::NcltPacket> packets(3);
  const std::uint64_t utimes[] = {1326030975726043ull, 1326030975226043ull, 1326030975826043ull};
  for (std::size_t k = 0; k < packets.size(); ++k) {
    packets[k].utime = utimes[k];
    packets[k].cloud.push_back(Eigen::Vector3f(1.0f, 2.0f, -3.0f), 10.0f, 0.0f, 5);
  }
  io::write_nclt_hits(dir / "hits.bin", packets);
  const auto r = convert(dir / "hits.bin", dir / "out.ply", " --from nclt-hits");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PointCloud cloud = io::read_ply(dir / "out.ply");
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.time_s[0], 0.0f);
  EXPECT_EQ(cloud.time_s[1], -0.5f);
  EXPECT_EQ(cloud.time_s[2], 0.1f);
}

TEST(CliConvert, NpyThatIsNotAnNx3COrderArraySaysWhatIsWrong) {
  const auto dir = test::scratch_dir("convert-npy-shape");
  const std::vector<float> values(6, 1.0f);
  // Each once said only "got dtype <f4 with 2 dimensions".
  io::write_npy(dir / "cols.npy", values.data(), 4, {2, 2});
  auto r = convert(dir / "cols.npy", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "cols.npy").string() +
                       ": expected at least 3 columns (x, y, z [, intensity]), got 2 (shape "
                       "(2, 2))"),
            std::string::npos)
      << r.err;
  io::write_npy(dir / "fortran.npy", values, {2, 3}, true);
  r = convert(dir / "fortran.npy", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "fortran.npy").string() +
                       ": array of shape (2, 3) is stored in Fortran (column-major) order, which "
                       "is not read"),
            std::string::npos)
      << r.err;
  io::write_npy(dir / "flat.npy", values, {6});
  r = convert(dir / "flat.npy", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "flat.npy").string() +
                       ": expected a 2-dimensional N x 3 (or wider) array of x, y, z [, "
                       "intensity], got shape (6,) with 1 dimensions"),
            std::string::npos)
      << r.err;
  expect_nothing_written(dir / "out.ply");
  // The same values in C order convert.
  io::write_npy(dir / "good.npy", values, {2, 3});
  r = convert(dir / "good.npy", dir / "out.ply");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("2 points"), std::string::npos) << r.out;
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

TEST(CliConvert, AsciiAndCompressedTogetherIsAUsageError) {
  const auto dir = test::scratch_dir("convert-two-encodings");
  const auto scan = test::real_data_dir() / "kitti_seq07" / "0000000000.bin";
  const auto r = convert(scan, dir / "out.pcd", " --ascii --compressed");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--ascii and --compressed exclude each other"), std::string::npos) << r.err;
  expect_nothing_written(dir / "out.pcd");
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

// A symbolic link to nothing is the user's too: without --force it is refused, not replaced by
// the converted file.
TEST(CliConvert, RefusesALinkToNothingWithoutForce) {
  const auto dir = test::scratch_dir("convert-dangling");
  std::filesystem::create_symlink(dir / "elsewhere.ply", dir / "link.ply");
  const auto bunny = test::real_data_dir() / "pcl_bunny" / "bun0.pcd";
  const auto r = convert(bunny, dir / "link.ply");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "link.ply").string() + " exists; pass --force"), std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::is_symlink(dir / "link.ply"));
  EXPECT_EQ(std::filesystem::read_symlink(dir / "link.ply"), dir / "elsewhere.ply");
}

// --force replaces a file, never a device, FIFO or socket (as root, `--out /dev/null --force`
// deleted /dev/null and left a regular file there).
TEST(CliConvert, NeverReplacesAFifoEvenWithForce) {
  const auto dir = test::scratch_dir("convert-fifo");
  ASSERT_EQ(::mkfifo((dir / "fifo.ply").c_str(), 0644), 0);
  const auto bunny = test::real_data_dir() / "pcl_bunny" / "bun0.pcd";
  const auto r = convert(bunny, dir / "fifo.ply", " --force");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find((dir / "fifo.ply").string() + ": is a device, FIFO or socket"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::is_fifo(dir / "fifo.ply"));
}

}  // namespace
}  // namespace sb
