// Checkpoint container and store: round trip, damage detection, fallback, retention.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>
#include <random>

#include <unistd.h>

#include "lib/run/atomic_file.h"
#include "lib/run/checkpoint.h"
#include "lib/run/checkpoint_store.h"
#include "lib/core/checksum.h"
#include "tests/experiment/test_paths.h"

namespace ecodrive {
namespace {
namespace fs = std::filesystem;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = testing_support::ScratchPath("ckpt_" + name);
  fs::create_directories(dir);
  return dir;
}

Checkpoint Sample(std::int64_t episode) {
  Checkpoint c;
  c.config_hash = 0x1234abcdULL;
  c.episode = episode;
  c.Put("agent", std::string("weights\0with\0nul", 16));
  c.Put("metrics", "episode,return\n1,-3.5\n");
  std::string big(5000, '\0');
  std::mt19937_64 rng(episode);
  for (auto& ch : big) ch = static_cast<char>(rng() & 0xff);
  c.Put("replay", big);
  c.Put("empty", "");
  return c;
}

TEST(Fnv1a64, PublishedTestVectors) {
  // Reference values from the FNV authors' test suite (isthe.com/chongo/tech/comp/fnv).
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Checkpoint, RoundTripKeepsEverySectionExactly) {
  const Checkpoint c = Sample(42);
  const ParsedCheckpoint p = ParseCheckpoint(SerializeCheckpoint(c));
  ASSERT_EQ(p.status, CheckpointStatus::kOk);
  EXPECT_EQ(p.checkpoint.episode, 42);
  EXPECT_EQ(p.checkpoint.config_hash, c.config_hash);
  EXPECT_EQ(p.checkpoint.sections, c.sections);
  EXPECT_EQ(p.checkpoint.Get("agent").size(), 16u);
  EXPECT_THROW(p.checkpoint.Get("missing"), std::runtime_error);
}

TEST(Checkpoint, EveryTruncationIsDetected) {
  const std::string bytes = SerializeCheckpoint(Sample(3));
  for (std::size_t len = 0; len < bytes.size(); len += (len < 64 ? 1 : 97)) {
    const auto status = ParseCheckpoint(std::string_view(bytes).substr(0, len)).status;
    EXPECT_NE(status, CheckpointStatus::kOk) << "length " << len;
  }
  EXPECT_EQ(ParseCheckpoint(std::string_view(bytes).substr(0, bytes.size() - 1)).status,
            CheckpointStatus::kTruncated);
  EXPECT_EQ(ParseCheckpoint(std::string_view(bytes).substr(0, bytes.size() / 2)).status,
            CheckpointStatus::kTruncated);
}

TEST(Checkpoint, EveryBitFlipIsDetected) {
  Checkpoint small;
  small.episode = 7;
  small.config_hash = 99;
  small.Put("a", "xyz");
  small.Put("b", "0123456789");
  const std::string bytes = SerializeCheckpoint(small);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::string damaged = bytes;
      damaged[i] = static_cast<char>(damaged[i] ^ (1 << bit));
      EXPECT_NE(ParseCheckpoint(damaged).status, CheckpointStatus::kOk) << "byte " << i << " bit " << bit;
    }
  }
  // A flip inside the payload of a large file is reported as a checksum mismatch.
  std::string big = SerializeCheckpoint(Sample(1));
  big[big.size() / 2] ^= 0x10;
  EXPECT_EQ(ParseCheckpoint(big).status, CheckpointStatus::kChecksumMismatch);
}

TEST(Checkpoint, GarbageIsNotACheckpoint) {
  EXPECT_EQ(ParseCheckpoint("hello world, this is not a checkpoint file at all").status,
            CheckpointStatus::kBadMagic);
}

TEST(CheckpointStore, KeepsTheNewestN) {
  const fs::path dir = FreshDir("keep");
  CheckpointStore store(dir, 2);
  for (int e : {10, 20, 30, 40}) store.Write(Sample(e));
  const auto files = store.List();
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "ckpt-00000030.bin");
  EXPECT_EQ(files[1].filename(), "ckpt-00000040.bin");
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << "temp file left: " << entry.path();
  }
  fs::remove_all(dir);
}

TEST(CheckpointStore, FallsBackToThePreviousValidCheckpointWithAMessage) {
  const fs::path dir = FreshDir("fallback");
  CheckpointStore store(dir, 5);
  store.Write(Sample(100));
  store.Write(Sample(200));
  const fs::path newest = store.Write(Sample(300));
  // Corrupt the newest (bit flip) and truncate the second newest.
  std::string bytes = ReadFileBytes(newest);
  bytes[bytes.size() / 3] ^= 0x01;
  WriteFileAtomically(newest, bytes);
  const fs::path second = dir / "ckpt-00000200.bin";
  const std::string b2 = ReadFileBytes(second);
  WriteFileAtomically(second, b2.substr(0, b2.size() - 100));

  WriteFileAtomically(dir / "ckpt-00000400.bin.tmp.12345", "half a file");  // a killed write
  const auto loaded = store.LoadNewestValid(Sample(0).config_hash);
  EXPECT_FALSE(fs::exists(dir / "ckpt-00000400.bin.tmp.12345"));
  ASSERT_TRUE(loaded.checkpoint.has_value());
  EXPECT_EQ(loaded.checkpoint->episode, 100);
  EXPECT_EQ(loaded.checkpoint->sections, Sample(100).sections);
  ASSERT_EQ(loaded.messages.size(), 2u);
  EXPECT_EQ(loaded.messages[0],
            "checkpoint ckpt-00000300.bin is corrupt (checksum mismatch); using ckpt-00000100.bin");
  EXPECT_EQ(loaded.messages[1], "checkpoint ckpt-00000200.bin is truncated; using ckpt-00000100.bin");
  // The damaged files are set aside and never outrank the resumed run's checkpoints.
  EXPECT_TRUE(fs::exists(dir / "ckpt-00000300.bin.corrupt"));
  ASSERT_EQ(store.List().size(), 1u);
  fs::remove_all(dir);
}

TEST(CheckpointStore, CorruptFilesArePrunedToKeep) {
  const fs::path dir = FreshDir("corrupt_prune");
  CheckpointStore store(dir, 2);
  // Five crashes, each leaving the newest checkpoint damaged, each followed by a resume.
  for (int crash = 1; crash <= 5; ++crash) {
    store.Write(Sample(100 * crash));
    const fs::path damaged = store.Write(Sample(100 * crash + 50));
    WriteFileAtomically(damaged, "garbage");
    const auto loaded = store.LoadNewestValid(Sample(0).config_hash);
    ASSERT_TRUE(loaded.checkpoint.has_value());
    EXPECT_EQ(loaded.checkpoint->episode, 100 * crash);
  }
  std::vector<std::string> corrupt;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".corrupt") != std::string::npos) corrupt.push_back(name);
  }
  std::sort(corrupt.begin(), corrupt.end());
  // keep = 2: the two newest damaged files stay for inspection, the older three are gone.
  EXPECT_EQ(corrupt, (std::vector<std::string>{"ckpt-00000450.bin.corrupt", "ckpt-00000550.bin.corrupt"}));
  fs::remove_all(dir);
}

TEST(CheckpointStore, NoValidCheckpointAndConfigMismatch) {
  const fs::path dir = FreshDir("none");
  CheckpointStore store(dir, 3);
  EXPECT_FALSE(store.LoadNewestValid(1).checkpoint.has_value());
  store.Write(Sample(5));
  try {
    store.LoadNewestValid(Sample(5).config_hash + 1);
    ADD_FAILURE() << "resumed with a different config";
  } catch (const std::runtime_error& e) {
    // D20: the message says what to do (an edited comment also changes the hash).
    EXPECT_NE(std::string(e.what()).find("undo the edit"), std::string::npos) << e.what();
  }
  store.RemoveNewerThan(4);
  EXPECT_TRUE(store.List().empty());
  fs::remove_all(dir);
}

TEST(CheckpointStore, FileNames) {
  EXPECT_EQ(CheckpointEpisodeFromName("ckpt-00000123.bin").value_or(-1), 123);
  EXPECT_FALSE(CheckpointEpisodeFromName("ckpt-12a.bin").has_value());
  EXPECT_FALSE(CheckpointEpisodeFromName("ckpt-1.bin.corrupt").has_value());
  EXPECT_FALSE(CheckpointEpisodeFromName("ckpt-.bin").has_value());
}

}  // namespace
}  // namespace ecodrive
