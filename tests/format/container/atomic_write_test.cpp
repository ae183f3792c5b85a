// Writes are atomic: a failed write leaves the previous file as it was and no temporary file; a
// killed writer leaves either no archive or a complete one.
#include <csignal>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include "format/container/archive_io.h"
#include "format/validate/validator.h"
#include "tests/format/container/synthetic_archive.h"
#include "tests/format/container/test_support.h"

namespace trillium::format {
namespace {

size_t entries(const std::filesystem::path& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) n += !e.path().empty();
  return n;
}

TEST(AtomicWrite, FailureKeepsThePreviousFileAndLeavesNoTemporary) {
  testing::ScratchDir dir("atomic");
  const std::filesystem::path target = dir / "a.glb";
  write_object_archive(target, testing::synthetic_object());
  const std::vector<uint8_t> before = testing::read_bytes(target);
  EXPECT_EQ(entries(dir.path()), 1u);
  ObjectArchive broken = testing::synthetic_object();
  broken.lobes[1].slices.item_count += 1;  // inconsistent: found when the writer reads it back
  EXPECT_THROW(write_object_archive(target, broken), std::invalid_argument);
  EXPECT_EQ(testing::read_bytes(target), before);
  EXPECT_EQ(entries(dir.path()), 1u) << "a temporary file was left behind";
  try {
    write_object_archive(dir / "missing" / "b.glb", testing::synthetic_object());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.glb"), std::string::npos) << e.what();
  }
}

// A writer killed at an arbitrary moment: the target is absent or a complete, valid archive
// (this holds whenever the kill lands, so the test does not depend on timing).
TEST(AtomicWrite, KilledWriterLeavesNoPartialArchive) {
  testing::ScratchDir dir("atomic_kill");
  const std::filesystem::path target = dir / "k.glb";
  testing::SyntheticOptions o;
  o.atlas_size = 32;
  const ObjectArchive a = testing::synthetic_object(o);
  std::mt19937 rng(std::random_device{}());
  for (int round = 0; round < 3; ++round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (;;) write_object_archive(target, a);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(rng() % 300));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    if (std::filesystem::exists(target)) {
      const validate::FileReport r = validate::validate_file(target);
      EXPECT_EQ(r.errors, 0u) << "round " << round << ": a partial archive survived a kill";
    }
  }
}

}  // namespace
}  // namespace trillium::format
