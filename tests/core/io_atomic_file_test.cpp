// Reports and calibration files are written whole or not at all: the atomic
// writer's refusals (links, devices, /dev), its failures (a read-only
// directory, a full disk) and that nothing of a failed write stays behind.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>

#include "lapsurgie/io/atomic_file.hpp"

namespace lapsurgie::io {
namespace {

namespace fs = std::filesystem;

std::string read_all(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() / ("lapsurgie-atomic-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(directory_);
    fs::create_directories(directory_);
  }
  void TearDown() override {
    fs::permissions(directory_, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(directory_);
  }
  /// Names in the directory other than `keep`: a failed or finished write leaves no temporary.
  [[nodiscard]] int others_than(const fs::path& directory, const std::string& keep) const {
    int n = 0;
    for (const auto& entry : fs::directory_iterator(directory)) n += entry.path().filename() != keep ? 1 : 0;
    return n;
  }
  fs::path directory_;
};

TEST_F(AtomicFile, ReplacesTheWholeFileWithItsModeAndLeavesNoTemporary) {
  const fs::path file = directory_ / "report.json";
  ASSERT_TRUE(write_file_atomically(file, "old\n"));
  const auto written = write_file_atomically(file, "new\n");
  ASSERT_TRUE(written) << written.error().message;
  EXPECT_EQ(written.value(), file);
  EXPECT_EQ(read_all(file), "new\n");
  EXPECT_EQ(others_than(directory_, "report.json"), 0);
  struct stat status {};
  ASSERT_EQ(::stat(file.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0077 & ~0044u, 0u) << "nothing beyond 0644";

  const fs::path secret = directory_ / "secret.json";
  ASSERT_TRUE(write_file_atomically(secret, "x", FileAccess::owner_only));
  ASSERT_EQ(::stat(secret.c_str(), &status), 0);
  EXPECT_EQ(status.st_mode & 0777, 0600u);
}

TEST_F(AtomicFile, LargeContentArrivesByteForByte) {
  const unsigned seed = 1601;
  SCOPED_TRACE("seed " + std::to_string(seed));
  std::mt19937 random(seed);
  std::string bytes(3u << 20, '\0');  // several write() calls' worth
  for (char& c : bytes) c = static_cast<char>(random() & 0xFFu);
  const fs::path file = directory_ / "big.bin";
  ASSERT_TRUE(write_file_atomically(file, bytes));
  EXPECT_EQ(read_all(file), bytes);
}

TEST_F(AtomicFile, ASymbolicLinkTargetIsRefusedAndWhatItPointsToIsUntouched) {
  const fs::path elsewhere = directory_ / "elsewhere";
  fs::create_directories(elsewhere);
  const fs::path victim = elsewhere / "victim.txt";
  std::ofstream(victim) << "precious\n";
  const fs::path link = directory_ / "report.json";
  fs::create_symlink(victim, link);
  const auto refused = write_file_atomically(link, "overwritten\n");
  ASSERT_FALSE(refused);
  EXPECT_TRUE(contains(refused.error().message, link.string())) << refused.error().message;
  EXPECT_TRUE(contains(refused.error().message, "symbolic link")) << refused.error().message;
  EXPECT_EQ(read_all(victim), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(others_than(directory_, "report.json"), 1) << "the link and the other directory, no temporary";

  // A dangling link is refused too: it would make the file appear elsewhere.
  const fs::path dangling = directory_ / "dangling.json";
  fs::create_symlink(elsewhere / "not-yet.json", dangling);
  EXPECT_FALSE(write_file_atomically(dangling, "x"));
  EXPECT_FALSE(fs::exists(elsewhere / "not-yet.json"));
}

TEST_F(AtomicFile, DevicesAndDevAreRefusedBeforeAnythingIsWritten) {
  const auto full = write_file_atomically("/dev/full", "x");
  ASSERT_FALSE(full);
  EXPECT_TRUE(contains(full.error().message, "/dev/full: cannot be written")) << full.error().message;
  EXPECT_TRUE(contains(full.error().message, "a device")) << full.error().message;
  const auto in_dev = check_atomic_target("/dev/lapsurgie-report.json");
  ASSERT_FALSE(in_dev);
  EXPECT_TRUE(contains(in_dev.error().message, "/dev")) << in_dev.error().message;
  EXPECT_FALSE(fs::exists("/dev/lapsurgie-report.json"));

  EXPECT_FALSE(write_file_atomically(directory_, "x")) << "a directory is not replaced";
  EXPECT_FALSE(write_file_atomically(directory_ / "missing" / "report.json", "x"));
  EXPECT_FALSE(write_file_atomically("", "x"));
  EXPECT_TRUE(check_atomic_target(directory_ / "report.json"));
}

TEST_F(AtomicFile, AReadOnlyDirectoryIsAnErrorNamingTheFile) {
  // Root ignores permission bits; sysfs refuses new files even to root.
  const bool root = ::geteuid() == 0;
  const fs::path read_only = root ? fs::path("/sys") : directory_ / "read-only";
  if (!root) {
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
  }
  SCOPED_TRACE("read-only directory " + read_only.string());
  const fs::path file = read_only / "lapsurgie-report.json";
  const auto refused = write_file_atomically(file, "x");
  ASSERT_FALSE(refused);
  EXPECT_TRUE(contains(refused.error().message, file.string() + ": cannot be written: create"))
      << refused.error().message;
  EXPECT_FALSE(fs::exists(file));
}

// A full disk, made with the file size limit: write() fails part-way (EFBIG)
// as it does with ENOSPC. Run in a child process (EXPECT_EXIT), so that the
// limit stays there; exits 0 when the failure was reported and left nothing.
int write_beyond_the_file_size_limit(const fs::path& file) {
  std::signal(SIGXFSZ, SIG_IGN);
  const rlimit limit{4096, 4096};
  if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) return 2;
  const auto failed = write_file_atomically(file, std::string(64 * 1024, 'x'));
  if (failed) {
    std::cerr << "written despite the limit\n";
    return 1;
  }
  std::cerr << failed.error().message << "\n";
  const bool named = contains(failed.error().message, file.string() + ": cannot be written: write");
  const bool old_kept = read_all(file) == "complete old report\n";
  int others = 0;
  for (const auto& entry : fs::directory_iterator(file.parent_path())) others += entry.path() != file ? 1 : 0;
  return named && old_kept && others == 0 ? 0 : 1;
}

TEST_F(AtomicFile, AFailedWriteIsAnErrorAndRemovesTheTemporary) {
  const fs::path file = directory_ / "report.json";
  ASSERT_TRUE(write_file_atomically(file, "complete old report\n"));
  EXPECT_EXIT(std::exit(write_beyond_the_file_size_limit(file)), ::testing::ExitedWithCode(0),
              "cannot be written: write: File too large");
}

}  // namespace
}  // namespace lapsurgie::io
