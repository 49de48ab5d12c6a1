#include "harc/launch/runtime_dir.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>
#include <harc/base/error.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace harc::launch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class RuntimeDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/harc_runtime_dir_test_XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    base_ = tmpl;
  }
  void TearDown() override { fs::remove_all(base_); }
  std::string base_;
};

std::string message_of(const std::string& path) {
  try {
    RuntimeDir d(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST_F(RuntimeDirTest, CreatesAPrivateDirectory) {
  const std::string p = base_ + "/rt";
  RuntimeDir d(p);
  struct stat st {};
  ASSERT_EQ(lstat(p.c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  EXPECT_EQ(st.st_mode & 0777, 0700u);
  d.write("x.xml", "hello");
  EXPECT_EQ(slurp(d.file("x.xml")), "hello");
  ASSERT_EQ(lstat(d.file("x.xml").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  d.write("x.xml", "again");  // replaced
  EXPECT_EQ(slurp(d.file("x.xml")), "again");
  EXPECT_NO_THROW(RuntimeDir{p});  // an existing private directory is fine
}

TEST_F(RuntimeDirTest, RefusesADirectoryOthersCanWrite) {
  const std::string p = base_ + "/open";
  ASSERT_EQ(mkdir(p.c_str(), 0700), 0);
  ASSERT_EQ(chmod(p.c_str(), 0777), 0);
  EXPECT_THAT(message_of(p), HasSubstr("has mode 0777; it must be private"));
}

TEST_F(RuntimeDirTest, RefusesADirectoryOfAnotherUser) {
  if (getuid() == 0) {  // root can give a directory away
    const std::string p = base_ + "/theirs";
    ASSERT_EQ(mkdir(p.c_str(), 0700), 0);
    ASSERT_EQ(chown(p.c_str(), 65534, 65534), 0);
    EXPECT_THAT(message_of(p), HasSubstr("is owned by uid 65534"));
  } else {  // anyone else finds one of root's
    EXPECT_THAT(message_of("/"), HasSubstr("is owned by uid 0"));
  }
}

TEST_F(RuntimeDirTest, RefusesASymlinkAndAFile) {
  const std::string target = base_ + "/target";
  ASSERT_EQ(mkdir(target.c_str(), 0700), 0);
  const std::string link = base_ + "/link";
  ASSERT_EQ(symlink(target.c_str(), link.c_str()), 0);
  EXPECT_THAT(message_of(link), HasSubstr("is a symbolic link"));
  std::ofstream(base_ + "/file") << "x";
  EXPECT_THAT(message_of(base_ + "/file"), HasSubstr("cannot open as a directory"));
}

TEST_F(RuntimeDirTest, APlantedSymlinkIsReplacedNeverFollowed) {
  const std::string victim = base_ + "/victim";
  std::ofstream(victim) << "precious";
  RuntimeDir d(base_ + "/rt");
  ASSERT_EQ(symlink(victim.c_str(), d.file("p.xml").c_str()), 0);
  // The temporary name too (the pid is predictable).
  const std::string tmp = d.file(".p.xml.tmp" + std::to_string(getpid()));
  ASSERT_EQ(symlink(victim.c_str(), tmp.c_str()), 0);
  d.write("p.xml", "profile");
  EXPECT_EQ(slurp(victim), "precious");
  EXPECT_EQ(slurp(d.file("p.xml")), "profile");
  struct stat st {};
  ASSERT_EQ(lstat(d.file("p.xml").c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  EXPECT_FALSE(fs::exists(fs::symlink_status(tmp)));
}

TEST_F(RuntimeDirTest, FileNamesArePlain) {
  RuntimeDir d(base_ + "/rt");
  for (const char* bad : {"", ".", "..", "../x", "a/b"}) {
    EXPECT_THROW(d.write(bad, "x"), InvalidArgument) << bad;
  }
}

TEST(RuntimeDirDefault, PrefersXdgRuntimeDir) {
  const char* old = std::getenv("XDG_RUNTIME_DIR");
  const std::string saved = old ? old : "";
  setenv("XDG_RUNTIME_DIR", "/run/user/1000", 1);
  EXPECT_EQ(default_runtime_dir(), "/run/user/1000/harc-launch");
  setenv("XDG_RUNTIME_DIR", "relative", 1);  // not absolute: ignored
  EXPECT_EQ(default_runtime_dir(), "/tmp/harc-launch-" + std::to_string(getuid()));
  unsetenv("XDG_RUNTIME_DIR");
  EXPECT_EQ(default_runtime_dir(), "/tmp/harc-launch-" + std::to_string(getuid()));
  if (old) setenv("XDG_RUNTIME_DIR", saved.c_str(), 1);
}

}  // namespace
}  // namespace harc::launch
