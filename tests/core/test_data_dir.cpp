#include <cstdlib>
#include <unistd.h>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "ara/core/data_dir.hpp"
#include "ara/core/error.hpp"

namespace ara::core {
namespace {
namespace fs = std::filesystem;

// Two data directories, `second` holding models/m.urdf; removed at the end. Each test (ctest runs
// them as processes side by side) has its own: named by the random seed alone (0 unless shuffled),
// one test's TearDown removed the other's files while it ran (seen under ctest -j2).
struct TwoDirs : ::testing::Test {
  fs::path root = fs::temp_directory_path() / ("ara_data_dir_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::path first = root / "first", second = root / "second";
  void SetUp() override {
    fs::create_directories(first);
    fs::create_directories(second / "models");
    std::ofstream(second / "models" / "m.urdf") << "<robot/>";
  }
  void TearDown() override { fs::remove_all(root); }
};

TEST_F(TwoDirs, FirstDirectoryHoldingTheFileWins) {
  EXPECT_EQ(find_data_file("models/m.urdf", {first, second}), (second / "models" / "m.urdf").string());
  std::ofstream(first / "m.urdf") << "<robot/>";
  EXPECT_EQ(find_data_file("m.urdf", {first, second}), (first / "m.urdf").string());
}

TEST_F(TwoDirs, ErrorNamesTheFileAndEveryPlaceLooked) {
  fs::create_directories(second / "models" / "dir.urdf");  // a directory is not a data file
  for (const char* file : {"models/none.urdf", "models/dir.urdf"}) {
    try {
      find_data_file(file, {first, second});
      FAIL() << file << " was found";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(std::string(file) + ": no such data file"), std::string::npos) << m;
      EXPECT_NE(m.find((first / file).string()), std::string::npos) << m;
      EXPECT_NE(m.find((second / file).string()), std::string::npos) << m;
      EXPECT_NE(m.find(kDataDirVariable), std::string::npos) << m;
    }
  }
}

TEST(DataDirs, EnvironmentOverridesTheProgramsLocation) {
  const char* before = std::getenv(kDataDirVariable);
  const std::string saved = before ? before : "";
  setenv(kDataDirVariable, "/some/where", 1);
  EXPECT_EQ(data_dirs(), std::vector<fs::path>{"/some/where"});
  setenv(kDataDirVariable, "", 1);  // empty: as if unset
  const std::vector<fs::path> dirs = data_dirs();
  ASSERT_EQ(dirs.size(), 1u);
  // This test binary's directory is <build>/tests: the data is looked for in <build>/share/ara.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  EXPECT_EQ(dirs[0], exe.parent_path().parent_path() / "share" / "ara");
  if (before)
    setenv(kDataDirVariable, saved.c_str(), 1);
  else
    unsetenv(kDataDirVariable);
}

}  // namespace
}  // namespace ara::core
