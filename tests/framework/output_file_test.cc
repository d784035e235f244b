// OutputFile and the writers built on it (SignalLog::WriteCsv, EventLog::WriteCsv): a failed
// write is an exception naming the file, and never leaves a partial file under its name.
#include "poincare/framework/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/file_size_limit.h"
#include "poincare/framework/simulation_log.h"

namespace poincare {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A fresh folder under the temporary folder, removed afterwards.
class OutputFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("poincare_output_file_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // The names in the folder (to see that no temporary file is left).
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }
  static std::string Read(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }
  fs::path dir_;
};

// A log of `rows` samples of 3 values (about 60 bytes a row as CSV).
SignalLog MakeLog(int rows) {
  SignalLog log({"a", "b", "c"});
  for (int i = 0; i < rows; ++i) log.Add(0.001 * i, Eigen::Vector3d(i, 0.5 * i, 1.0 / (i + 1)));
  return log;
}

TEST_F(OutputFileTest, CommitReplacesTheFileAndLeavesNoTemporary) {
  const fs::path path = dir_ / "out.csv";
  { std::ofstream(path) << "old"; }
  OutputFile file(path.string(), "Test()");
  file.stream() << "new\n";
  EXPECT_EQ(Read(path), "old");  // untouched until the commit
  file.Commit();
  EXPECT_EQ(Read(path), "new\n");
  EXPECT_EQ(Names(), std::vector<std::string>{"out.csv"});
}

TEST_F(OutputFileTest, AnUncommittedFileLeavesThePathAsItWas) {
  const fs::path path = dir_ / "out.csv";
  { std::ofstream(path) << "old"; }
  {
    OutputFile file(path.string(), "Test()");
    file.stream() << "half a table";
  }  // e.g. an exception between the writes and the commit
  EXPECT_EQ(Read(path), "old");
  EXPECT_EQ(Names(), std::vector<std::string>{"out.csv"});
}

TEST_F(OutputFileTest, WritingToAFullDeviceThrowsNamingIt) {
  // /dev/full accepts the open and fails every write with ENOSPC.
  const SignalLog log = MakeLog(100000);  // 6 MB, far more than a stream buffer
  try {
    log.WriteCsv("/dev/full");
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("SignalLog::WriteCsv(): writing '/dev/full' failed: No space "
                                    "left on device"));
  }
  EventLog events;
  events.Add({.time_sec = 1.0, .guard_name = "impact", .system_path = "ball",
              .state_before = Eigen::Vector2d(0, -1), .state_after = Eigen::Vector2d(0, 1)});
  EXPECT_THROW(events.WriteCsv("/dev/full"), std::exception);
}

TEST_F(OutputFileTest, AFailedWriteOfARegularFileLeavesNoPartialFile) {
  // A file-size limit makes writes past 64 kB fail (EFBIG), as a full disk would.
  const fs::path path = dir_ / "big.csv";
  { std::ofstream(path) << "previous run"; }
  const SignalLog log = MakeLog(100000);
  std::string message;
  {
    const test::ScopedFileSizeLimit limit(64 * 1024);
    ASSERT_TRUE(limit.ok());
    try {
      log.WriteCsv(path.string());
    } catch (const std::exception& e) {
      message = e.what();
    }
  }
  EXPECT_THAT(message, HasSubstr("SignalLog::WriteCsv(): writing '" + path.string() +
                                 "' failed: File too large; the file was left as it was."));
  EXPECT_EQ(Read(path), "previous run");
  EXPECT_EQ(Names(), std::vector<std::string>{"big.csv"});
}

TEST_F(OutputFileTest, AFolderThatDoesNotExistOrCannotHoldFilesIsNamed) {
  const std::string missing = (dir_ / "no" / "such" / "x.csv").string();
  EXPECT_THAT(CheckOutputPath(missing),
              HasSubstr("the folder '" + (dir_ / "no" / "such").string() + "' does not exist"));
  try {
    MakeLog(3).WriteCsv(missing);
    FAIL() << "no exception";
  } catch (const std::exception& e) {
    EXPECT_THAT(e.what(), HasSubstr("SignalLog::WriteCsv(): cannot write '" + missing + "'"));
  }
  // /proc holds no new files, even for root.
  EXPECT_THAT(CheckOutputPath("/proc/poincare_test.csv"),
              HasSubstr("no file can be created in the folder '/proc'"));
  EXPECT_THAT(CheckOutputPath(dir_.string()), HasSubstr("it is a folder"));
  EXPECT_THAT(CheckOutputPath(""), HasSubstr("the path is empty"));
  EXPECT_EQ(CheckOutputPath((dir_ / "ok.csv").string()), "");
  EXPECT_EQ(CheckOutputPath("/dev/null"), "");
  EXPECT_EQ(Names(), std::vector<std::string>{});  // the probe removed its file
}

TEST_F(OutputFileTest, StandardOutputRedirectedToAFileIsWrittenInPlace) {
  // /dev/stdout -> /proc/self/fd/1 -> the file: replacing the file would detach the output.
  const fs::path path = dir_ / "redirected.txt";
  const int saved = ::dup(1);
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(fd, 0);
  ::dup2(fd, 1);
  ::close(fd);
  struct stat info_before {};
  ::stat(path.c_str(), &info_before);
  MakeLog(2).WriteCsv("/dev/stdout");
  ::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  struct stat info_after {};
  ::stat(path.c_str(), &info_after);
  EXPECT_EQ(info_before.st_ino, info_after.st_ino);  // the same file, not a replacement
  EXPECT_THAT(Read(path), HasSubstr("time_sec,a,b,c\n"));
}

TEST_F(OutputFileTest, ASymbolicLinkIsWrittenThrough) {
  const fs::path target = dir_ / "target.csv", link = dir_ / "link.csv";
  { std::ofstream(target) << "old"; }
  fs::create_symlink(target, link);
  MakeLog(2).WriteCsv(link.string());
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_THAT(Read(target), HasSubstr("time_sec,a,b,c\n0,0,0,1\n"));
}

}  // namespace
}  // namespace poincare
