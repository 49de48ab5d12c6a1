#pragma once
// Where harc's data lives: deploy/ device files, maps, parameter files, cells, behaviour maps
// and the trained models the components default to. One data root serves every default:
//   1. $HARC_DATA_DIR when set and not empty;
//   2. else <dir of the executable>/../share/harc: <prefix>/share/harc when installed
//      (cmake --install, the Debian packages), <build>/share/harc in a build tree, which
//      CMake makes a link to the source tree (tools/packaging/packaging.cmake);
//   3. else the current directory (an executable copied elsewhere: the old behaviour).
// The data root mirrors the source tree's layout, so one relative name
// ("deploy/walker/walker_can.yaml", "components/skeleton_forecaster/models/knn_default.bin")
// is valid in both.

#include <string>

namespace harc {

/// The data root (see above), without a trailing slash; computed on every call (cheap, and
/// a test may change $HARC_DATA_DIR).
std::string data_root();

/// `relative` under data_root(); an absolute path, or an empty one, is returned unchanged.
std::string data_path(const std::string& relative);

/// A file named by a user (parameter file, -p): a relative path that names nothing under the
/// current directory but a file under the data root resolves there, so that an installed
/// deployment's `map: deploy/maps/x.yaml` works from any directory; otherwise unchanged (the
/// caller's existence check then names the path as given).
std::string resolve_data_file(const std::string& path);

}  // namespace harc
