// The data folder lookup (data_dir.h): HDRIVE_DATA_DIR first, else the install layout beside the
// executable; a missing folder is reported, never guessed.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "hdrive/runtime/data_dir.h"

namespace hdrive::runtime {
namespace {

namespace fs = std::filesystem;

class DataDir : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hdrive-data-dir-" + std::to_string(::getpid()));
    fs::create_directories(root_ / "bin");
    fs::create_directories(root_ / "share" / "hdrive" / "deploy");
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(DataDir, InstallLayoutBesideTheExecutable) {
  const auto d = find_data_dir(nullptr, (root_ / "bin").string());
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(fs::path(*d), fs::canonical(root_ / "share" / "hdrive"));
  EXPECT_EQ(find_data_dir("", (root_ / "bin").string()), d) << "an empty HDRIVE_DATA_DIR counts as unset";
}

TEST_F(DataDir, EnvironmentWinsAndIsNotGuessedPast) {
  const fs::path other = root_ / "elsewhere";
  fs::create_directories(other);
  EXPECT_EQ(fs::path(*find_data_dir(other.c_str(), (root_ / "bin").string())), fs::canonical(other));
  // A wrong HDRIVE_DATA_DIR is missing, even though the install layout exists.
  EXPECT_FALSE(find_data_dir((root_ / "nowhere").c_str(), (root_ / "bin").string()).has_value());
}

TEST_F(DataDir, MissingFolderIsAnErrorThatSaysWhatToDo) {
  EXPECT_FALSE(find_data_dir(nullptr, (root_ / "share" / "hdrive").string()).has_value());  // no share/hdrive beside it
  ::setenv("HDRIVE_DATA_DIR", (root_ / "nowhere").c_str(), 1);
  try {
    (void)data_dir();
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((root_ / "nowhere").string() + " (HDRIVE_DATA_DIR)"), std::string::npos) << m;
    EXPECT_NE(m.find("set HDRIVE_DATA_DIR"), std::string::npos) << m;
  }
  ::setenv("HDRIVE_DATA_DIR", root_.c_str(), 1);
  EXPECT_EQ(fs::path(data_path("deploy/x.yaml")), fs::canonical(root_) / "deploy/x.yaml");
  ::unsetenv("HDRIVE_DATA_DIR");
}

}  // namespace
}  // namespace hdrive::runtime
