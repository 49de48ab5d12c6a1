#include <harc/base/data_path.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace harc {

namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

}  // namespace

std::string data_root() {
  if (const char* env = std::getenv("HARC_DATA_DIR"); env != nullptr && *env != '\0') {
    std::string root = env;
    while (root.size() > 1 && root.back() == '/') root.pop_back();
    return root;
  }
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto share = exe.parent_path().parent_path() / "share" / "harc";
    if (std::filesystem::is_directory(share, ec)) return share.string();
  }
  return ".";
}

std::string data_path(const std::string& relative) {
  if (relative.empty() || relative.front() == '/') return relative;
  return data_root() + "/" + relative;
}

std::string resolve_data_file(const std::string& path) {
  if (path.empty() || path.front() == '/' || exists(path)) return path;
  const std::string under_root = data_path(path);
  return exists(under_root) ? under_root : path;
}

}  // namespace harc
