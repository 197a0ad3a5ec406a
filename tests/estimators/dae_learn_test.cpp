// The LibTorch-free parts of estimators/learn: the fit loop and the weights file header.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/sha256.hpp"
#include "estimators/learn/checkpoint.hpp"
#include "estimators/learn/fit.hpp"
#include "tests/support/test_paths.hpp"

namespace sb::learn {
namespace {

// A fake network whose validation loss follows a script: fit() must stop after `patience`
// epochs without improvement and restore the best epoch.
TEST(EstimatorsDaeLearn, EarlyStoppingRestoresTheBestEpoch) {
  const std::vector<double> script = {1.0, 0.8, 0.7, 0.75, 0.71, 0.9, 0.5};
  int epoch = 0, restored_at = -1, kept_at = -1;
  std::vector<std::vector<std::size_t>> batches;
  FitCallbacks cb;
  cb.train_batch = [&](const std::vector<std::size_t>& b) {
    batches.push_back(b);
    return 1.0;
  };
  cb.validation_loss = [&] { return script[static_cast<std::size_t>(epoch++)]; };
  cb.keep_best = [&] { kept_at = epoch; };
  cb.restore_best = [&] { restored_at = kept_at; };
  FitOptions o;
  o.epochs = 7;
  o.patience = 3;
  o.batch_size = 4;
  int reports = 0;
  const FitResult r = fit(10, o, cb, [&](const FitProgress&) { ++reports; });
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.validation_loss.size(), 6u);  // epochs 4, 5, 6 do not beat 0.7
  EXPECT_EQ(r.best_epoch, 3);
  EXPECT_DOUBLE_EQ(r.best_validation_loss, 0.7);
  EXPECT_EQ(restored_at, 3);
  EXPECT_EQ(reports, 6 * (3 + 1));  // 3 batches and the epoch end, per epoch
  // Every epoch visits each sample once, in a seeded order.
  ASSERT_EQ(batches.size(), 18u);
  std::vector<int> seen(10, 0);
  for (int b = 0; b < 3; ++b) {
    for (std::size_t i : batches[static_cast<std::size_t>(b)]) ++seen[i];
  }
  EXPECT_EQ(seen, std::vector<int>(10, 1));
  EXPECT_NE(batches[0], batches[3]);  // reshuffled between epochs
}

TEST(EstimatorsDaeLearn, CheckpointRoundTripAndErrors) {
  const auto dir = sb::test::scratch_dir("learn_checkpoint");
  Checkpoint ck;
  ck.meta["projection.size"] = "600";
  ck.meta["data.manifest_hash"] = "0123456789abcdef";
  ck.tensors = std::string("\0\n\nbinary\xff", 10);
  const auto path = dir / "w.pt";
  write_checkpoint(path, ck);
  const Checkpoint back = read_checkpoint(path);
  EXPECT_EQ(back.meta, ck.meta);
  EXPECT_EQ(back.tensors, ck.tensors);
  EXPECT_DOUBLE_EQ(back.number("projection.size"), 600.0);
  EXPECT_THROW(back.get("missing"), InputError);
  EXPECT_THROW(back.number("data.manifest_hash"), InputError);
  ck.meta["bad key"] = "x";
  EXPECT_THROW(write_checkpoint(dir / "bad.pt", ck), std::invalid_argument);
  std::ofstream(dir / "junk.pt") << "statebench-checkpoint 1\nno equals sign\n\n";
  try {
    read_checkpoint(dir / "junk.pt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.pt:2"), std::string::npos) << e.what();
  }
}

TEST(EstimatorsDaeLearn, ADamagedTensorByteIsFoundByTheHeadersDigest) {
  const auto dir = sb::test::scratch_dir("learn_checkpoint_digest");
  Checkpoint ck;
  ck.meta["kind"] = "test";
  ck.tensors = std::string(4096, '\x5a');
  const auto path = dir / "w.pt";
  write_checkpoint(path, ck);
  std::string bytes = io::read_file(path);
  const std::size_t start = bytes.find("\n\n") + 2;
  EXPECT_NE(bytes.find("tensor_sha256=" + io::sha256_hex(ck.tensors) + "\n"), std::string::npos);
  // One byte of the tensors changed, the length kept: only the digest can tell.
  bytes[start + 1000] = '\x5b';
  std::ofstream(dir / "damaged.pt", std::ios::binary) << bytes;
  try {
    read_checkpoint(dir / "damaged.pt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("damaged.pt: byte " + std::to_string(start)),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("do not match the header's tensor_sha256"),
              std::string::npos)
        << e.what();
  }
  // A file written before the digest was recorded still reads.
  std::string old = io::read_file(path);
  const std::size_t line = old.find("tensor_sha256=");
  old.erase(line, old.find('\n', line) + 1 - line);
  std::ofstream(dir / "old.pt", std::ios::binary) << old;
  EXPECT_EQ(read_checkpoint(dir / "old.pt").tensors, ck.tensors);
  // Every shipped weights file carries its digest, and it holds.
  int shipped = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(sb::test::source_dir() / "models" / "weights")) {
    if (e.path().extension() != ".pt") continue;
    ++shipped;
    EXPECT_NE(io::read_file(e.path()).find("\ntensor_sha256="), std::string::npos) << e.path();
    EXPECT_NO_THROW(read_checkpoint(e.path())) << e.path();
  }
  EXPECT_GE(shipped, 14);
}

}  // namespace
}  // namespace sb::learn
