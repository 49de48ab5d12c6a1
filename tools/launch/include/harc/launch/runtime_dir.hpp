#pragma once
// The launcher's private runtime directory (the generated DDS profiles live there). Another
// local user must not be able to plant files or symlinks in it: the directory is created
// with mode 0700, and an existing one is used only if it is a real directory (not a
// symlink), owned by this user, with no access for group or others. Files are written
// through the directory's descriptor without following symlinks: a temporary created with
// O_CREAT|O_EXCL|O_NOFOLLOW, then renamed over the final name (rename replaces a symlink,
// never the file it points to).
#include <string>

namespace harc::launch {

/// $XDG_RUNTIME_DIR/harc-launch when XDG_RUNTIME_DIR is set to an absolute path, else
/// /tmp/harc-launch-<uid>.
std::string default_runtime_dir();

class RuntimeDir {
 public:
  /// Creates `path` (its parent must exist) or checks the existing one as above.
  /// @throws IoError naming the path and what is wrong with it.
  explicit RuntimeDir(const std::string& path);
  ~RuntimeDir();
  RuntimeDir(const RuntimeDir&) = delete;
  RuntimeDir& operator=(const RuntimeDir&) = delete;

  const std::string& path() const { return path_; }
  /// path()/name.
  std::string file(const std::string& name) const;
  /// Replaces path()/name with `content` (mode 0600), never following a symlink.
  /// @throws InvalidArgument for a name with '/' (or "", ".", ".."); IoError on failure.
  void write(const std::string& name, const std::string& content) const;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace harc::launch
