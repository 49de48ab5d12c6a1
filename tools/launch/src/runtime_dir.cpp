#include "harc/launch/runtime_dir.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <harc/base/error.hpp>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace harc::launch {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& why) {
  throw IoError("runtime directory " + path + ": " + why);
}

std::string errno_text() { return std::strerror(errno); }

}  // namespace

std::string default_runtime_dir() {
  const char* xdg = std::getenv("XDG_RUNTIME_DIR");
  if (xdg && xdg[0] == '/') return std::string(xdg) + "/harc-launch";
  return "/tmp/harc-launch-" + std::to_string(getuid());
}

RuntimeDir::RuntimeDir(const std::string& path) : path_(path) {
  if (path.empty()) fail(path, "empty path");
  if (::mkdir(path.c_str(), 0700) != 0 && errno != EEXIST)
    fail(path, "cannot create: " + errno_text());
  // O_NOFOLLOW: a symlink planted under the name is refused, not followed; everything after
  // this goes through the descriptor, so the name cannot be swapped underneath us.
  fd_ = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) {
    struct stat st {};
    if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
      fail(path, "is a symbolic link; refusing to use it (remove it, or pass --runtime-dir)");
    }
    fail(path, "cannot open as a directory: " + errno_text());
  }
  struct stat st {};
  if (::fstat(fd_, &st) != 0) {
    const std::string why = errno_text();
    ::close(fd_);
    fail(path, "cannot stat: " + why);
  }
  std::string why;
  if (st.st_uid != ::getuid()) {
    why = "is owned by uid " + std::to_string(st.st_uid) + ", not by this user (uid " +
          std::to_string(::getuid()) + ")";
  } else if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    why = std::string("has mode ") + mode + "; it must be private (0700: chmod 700 " + path + ")";
  }
  if (!why.empty()) {
    ::close(fd_);
    fd_ = -1;
    fail(path, why + "; refusing to use it");
  }
}

RuntimeDir::~RuntimeDir() {
  if (fd_ >= 0) ::close(fd_);
}

std::string RuntimeDir::file(const std::string& name) const { return path_ + "/" + name; }

void RuntimeDir::write(const std::string& name, const std::string& content) const {
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) {
    throw InvalidArgument("runtime file name '" + name + "' must be a plain file name");
  }
  const std::string tmp = "." + name + ".tmp" + std::to_string(::getpid());
  const int flags = O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC;
  int fd = ::openat(fd_, tmp.c_str(), flags, 0600);
  if (fd < 0 && errno == EEXIST) {  // left by a killed launcher with our pid: ours to remove
    ::unlinkat(fd_, tmp.c_str(), 0);
    fd = ::openat(fd_, tmp.c_str(), flags, 0600);
  }
  if (fd < 0) fail(path_, "cannot create " + tmp + ": " + errno_text());
  std::size_t done = 0;
  while (done < content.size()) {
    const auto n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = errno_text();
      ::close(fd);
      ::unlinkat(fd_, tmp.c_str(), 0);
      fail(path_, "cannot write " + tmp + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) {
    const std::string why = errno_text();
    ::unlinkat(fd_, tmp.c_str(), 0);
    fail(path_, "cannot write " + tmp + ": " + why);
  }
  if (::renameat(fd_, tmp.c_str(), fd_, name.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlinkat(fd_, tmp.c_str(), 0);
    fail(path_, "cannot rename " + tmp + " to " + name + ": " + why);
  }
}

}  // namespace harc::launch
