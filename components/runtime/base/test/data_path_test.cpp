// harc::data_root / data_path / resolve_data_file: $HARC_DATA_DIR wins, else the executable's
// ../share/harc (in the build tree a link to the source tree), absolute paths pass unchanged.
#include <harc/base/data_path.hpp>

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;

class DataPath : public ::testing::Test {
 protected:
  void SetUp() override { ::unsetenv("HARC_DATA_DIR"); }
  void TearDown() override { ::unsetenv("HARC_DATA_DIR"); }
};

TEST_F(DataPath, BuildTreeRootIsShareHarcBesideTheExecutableAndHoldsTheDeviceFiles) {
  const std::string root = harc::data_root();
  EXPECT_EQ(fs::path(root).filename(), "harc");
  EXPECT_EQ(fs::path(root).parent_path().filename(), "share");
  EXPECT_TRUE(fs::is_regular_file(harc::data_path("deploy/walker/walker_can.yaml")))
      << harc::data_path("deploy/walker/walker_can.yaml");
}

TEST_F(DataPath, EnvironmentOverridesAndAbsolutePathsPassUnchanged) {
  ::setenv("HARC_DATA_DIR", "/opt/harc-data/", 1);
  EXPECT_EQ(harc::data_root(), "/opt/harc-data");
  EXPECT_EQ(harc::data_path("deploy/maps/x.yaml"), "/opt/harc-data/deploy/maps/x.yaml");
  EXPECT_EQ(harc::data_path("/etc/harc/x.yaml"), "/etc/harc/x.yaml");
  EXPECT_EQ(harc::data_path(""), "");
  ::setenv("HARC_DATA_DIR", "", 1);  // empty: as if unset
  EXPECT_NE(harc::data_root(), "");
}

TEST_F(DataPath, UserFileFallsBackToTheDataRootOnlyWhenTheCurrentDirectoryLacksIt) {
  const fs::path root =
      fs::temp_directory_path() / ("harc_data_path_test_" + std::to_string(::getpid()));
  fs::create_directories(root / "deploy");
  std::ofstream(root / "deploy" / "only_in_root.yaml") << "a: 1\n";
  ::setenv("HARC_DATA_DIR", root.c_str(), 1);
  EXPECT_EQ(harc::resolve_data_file("deploy/only_in_root.yaml"),
            (root / "deploy" / "only_in_root.yaml").string());
  EXPECT_EQ(harc::resolve_data_file("deploy/nowhere.yaml"), "deploy/nowhere.yaml");
  EXPECT_EQ(harc::resolve_data_file("/nowhere/x.yaml"), "/nowhere/x.yaml");
  fs::remove_all(root);
}

}  // namespace
