#pragma once
// Skeleton sequence files.
//
// harc skeleton file (".hsk", text, version 1) — one header block, then one line per frame:
//
//   harc-skeleton 1
//   layout kinect_v2_25
//   subject S07
//   workcell W3        (optional: the recording's layout)
//   frame_id world
//   fps 30
//   frames 1800
//   <t s> <25 tracking digits, 0/1/2, Kinect v2 order> <x0 y0 z0 … x24 y24 z24, metres>
//
// Lines starting with '#' are comments. Readers reject another magic, version or layout, a
// frame line with the wrong number of fields, a tracking digit outside 0..2, a non-finite
// coordinate or a frame count that does not match, naming the file and the line.
//
// HA4M-style export (Azure Kinect body tracking, one frame per line, separated by spaces,
// tabs or commas): `<frame index> <timestamp µs>` followed by 32 joints in K4ABT order, each
// either (x y z) or (x y z confidence) or (x y z qw qx qy qz confidence); positions in mm in
// the depth camera frame. The group size is inferred from the field count (98, 130 or 258).
// A first line whose first field is not a number is taken as a column header and skipped.
// The exact column order of HA4M's own files could not be checked offline; the layout above is
// the Azure Kinect SDK's, and the reader's error message names what it expected.
//
// HA4M recordings are named <subject><video>, e.g. IDU001V001 = subject IDU001, video 001; the
// subject (the split unit) is taken from the file name by a regular expression.
#include <iosfwd>
#include <string>
#include <vector>

#include "harc/skeleton/skeleton.hpp"

namespace harc::skeleton {

/// @throws SkeletonError on any malformed content (message names the source and line).
Sequence read_hsk(std::istream& in, const std::string& source_name = "<stream>");
Sequence read_hsk_file(const std::string& path);
void write_hsk(std::ostream& out, const Sequence& seq);
/// @throws SkeletonError when the file cannot be written.
void write_hsk_file(const std::string& path, const Sequence& seq);

/// Reads an HA4M-style Azure Kinect export and maps it to Kinect v2 (see azure_to_kinect_v2).
/// Output in metres, frame_id "azure_depth_camera", t from the timestamps (first frame t = 0).
/// @param subject stored as Sequence::subject (the split unit)
/// @throws SkeletonError on malformed lines, non-finite values or an empty file.
Sequence read_ha4m_export(std::istream& in, const std::string& subject,
                          const std::string& source_name = "<stream>");
Sequence read_ha4m_export_file(const std::string& path, const std::string& subject);

/// Default subject pattern: the leading letters and digits of a recording name
/// ("IDU001V001" → "IDU001", "S07_1" → "S07").
inline constexpr const char* kHa4mSubjectPattern = "^([A-Za-z]+[0-9]+)";
/// The subject of a recording: the first capture group of `pattern` (ECMAScript syntax) searched
/// in `name`, or the whole match when the pattern has no group.
/// @throws SkeletonError for an invalid pattern, no match or an empty subject.
std::string subject_from_recording(const std::string& name,
                                   const std::string& pattern = kHa4mSubjectPattern);

/// Where the depth camera stood. The Azure Kinect depth frame has x right, y down, z forward
/// (out of the lens). The z-up frame the models use has z against gravity; with the defaults
/// below it is the synthetic generator's "world" convention (x to the operator's right, y the
/// way the operator faces) for a camera that faces the operator:
///   d = (x_c, −sin θ·y_c + cos θ·z_c, −cos θ·y_c − sin θ·z_c)   (θ = pitch, camera tilted down)
///   p = R_z(yaw)·d + (0, 0, height)
/// yaw 180° turns "facing the camera" into "facing +y".
struct CameraMount {
  double pitch_deg = 0.0;  ///< downward tilt of the optical axis
  double yaw_deg = 180.0;  ///< rotation about z after levelling
  double height_m = 0.0;   ///< camera height above the floor (translation only)
};
Pose depth_camera_to_z_up(const Pose& camera, const CameraMount& mount);
/// Every frame of `seq` mapped by depth_camera_to_z_up; frame_id becomes "z_up".
/// @throws SkeletonError when seq.frame_id is not "azure_depth_camera".
void depth_camera_to_z_up(Sequence& seq, const CameraMount& mount);

/// Every *.txt / *.csv HA4M-style export in `dir` (sorted by name), subject from the file name
/// by `subject_pattern`, mapped to the z-up frame by `mount`.
/// @throws SkeletonError for a missing folder, no files, or any reader error.
std::vector<Sequence> load_ha4m_folder(const std::string& dir,
                                       const std::string& subject_pattern = kHa4mSubjectPattern,
                                       const CameraMount& mount = {});

}  // namespace harc::skeleton
