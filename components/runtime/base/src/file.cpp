#include <harc/base/error.hpp>
#include <harc/base/file.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace harc {

std::string read_file(const std::string& path, std::size_t max_bytes) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; fstat then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw IoError(path + ": cannot read: " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) throw IoError(path + ": cannot stat: " + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw FormatError(path + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode)) throw FormatError(path + ": not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw FormatError(str(path, ": ", st.st_size, " bytes, larger than the limit of ", max_bytes));
  }
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path + ": cannot read: " + std::strerror(errno));
    }
    if (n == 0) break;
    // The file may grow while it is read: the limit holds for what is read, too.
    if (out.size() + static_cast<std::size_t>(n) > max_bytes) {
      throw FormatError(str(path, ": larger than the limit of ", max_bytes, " bytes"));
    }
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

}  // namespace harc
