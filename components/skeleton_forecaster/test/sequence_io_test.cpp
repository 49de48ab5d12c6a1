#include "harc/skeleton/sequence_io.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "harc/skeleton/error.hpp"
#include "harc/skeleton/synthetic.hpp"

using namespace harc::skeleton;

namespace {
Sequence small() {
  GeneratorConfig g;
  g.seconds_per_session = 1.0;
  return generate_session(g, sample_subject(g, 3), 0);
}
std::string hsk(const Sequence& s) {
  std::ostringstream o;
  write_hsk(o, s);
  return o.str();
}
}  // namespace

TEST(SequenceIo, HskRoundTripKeepsEverythingTo10Micrometres) {
  const Sequence s = small();
  std::istringstream in(hsk(s));
  const Sequence r = read_hsk(in);
  EXPECT_EQ(r.subject, "S03");
  EXPECT_EQ(r.frame_id, "world");
  EXPECT_DOUBLE_EQ(r.fps, 30.0);
  ASSERT_EQ(r.frames.size(), s.frames.size());
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    EXPECT_NEAR(r.frames[i].t, s.frames[i].t, 1e-5);
    EXPECT_LT((r.frames[i].position - s.frames[i].position).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_EQ(r.frames[i].tracking, s.frames[i].tracking);
  }
}

TEST(SequenceIo, HskKeepsTheOptionalWorkcell) {
  Sequence s = small();
  s.workcell = "W4";
  std::istringstream in(hsk(s));
  const Sequence r = read_hsk(in);
  EXPECT_EQ(r.workcell, "W4");
  EXPECT_EQ(r.frame_id, "world");
  EXPECT_EQ(r.frames.size(), s.frames.size());
}

TEST(SequenceIo, HskRejectsMalformedFilesWithTheLine) {
  const std::string good = hsk(small());
  auto fails_with = [](const std::string& text, const std::string& needle) {
    std::istringstream in(text);
    try {
      read_hsk(in, "f.hsk");
    } catch (const SkeletonError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << needle;
  };
  fails_with("", "empty");
  fails_with("harc-skeleton 2\n", "version 2");
  fails_with("something else\n", "not a harc skeleton");
  std::string s = good;
  s.replace(s.find("kinect_v2_25"), 12, "azure_kinect");
  fails_with(s, "layout 'azure_kinect'");
  s = good;
  s.replace(s.find("frames 30"), 9, "frames 31");
  fails_with(s, "header says 31 frames");
  s = good;
  const auto last_line = s.rfind('\n', s.size() - 2);
  fails_with(s.substr(0, s.size() - 10) + "\n", "fields");
  s = good.substr(0, last_line + 1) + "0.9 2222222222222222222222222 nan" +
      std::string(74 * 2, ' ') + "\n";
  fails_with(s, "f.hsk:");
  s = good;
  s[s.find(" 2222") + 1] = '7';
  fails_with(s, "tracking digit");
}

TEST(SequenceIo, Ha4mExportIsMappedToKinectV2InMetres) {
  std::ostringstream o;
  o << "frame,timestamp_us";
  for (int j = 0; j < kAzureJoints; ++j) o << ",x" << j << ",y" << j << ",z" << j << ",c" << j;
  o << "\n";
  for (int f = 0; f < 3; ++f) {
    o << f << "," << 1000000 + f * 33333;
    for (int j = 0; j < kAzureJoints; ++j)
      o << "," << j * 10 << "," << -j * 10 << "," << 2000 + f << "," << (j == 14 ? 1 : 2);
    o << "\n";
  }
  std::istringstream in(o.str());
  const Sequence s = read_ha4m_export(in, "subject1");
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_NEAR(s.fps, 30.0, 0.01);
  EXPECT_NEAR(s.frames[2].t, 0.066666, 1e-6);
  EXPECT_NEAR(s.frames[0].position(kWristR, 0), 0.14, 1e-12);  // WRIST_RIGHT = Azure 14, mm → m
  EXPECT_NEAR(s.frames[1].position(kWristR, 2), 2.001, 1e-12);
  EXPECT_EQ(s.frames[0].tracking[kWristR], Tracking::kInferred);
  EXPECT_EQ(s.frames[0].tracking[kWristL], Tracking::kTracked);
  std::istringstream bad("0 0 1 2 3\n");
  EXPECT_THROW(read_ha4m_export(bad, "x"), SkeletonError);
  std::istringstream empty("# nothing\n");
  EXPECT_THROW(read_ha4m_export(empty, "x"), SkeletonError);
}

TEST(SequenceIo, Ha4mRecordingNamesGiveTheSubjectNotTheRecording) {
  EXPECT_EQ(subject_from_recording("IDU001V001"), "IDU001");
  EXPECT_EQ(subject_from_recording("IDU041V012"), "IDU041");
  EXPECT_EQ(subject_from_recording("S07_1"), "S07");
  EXPECT_EQ(subject_from_recording("rec_P3_take2", "P([0-9]+)"), "3");
  EXPECT_EQ(subject_from_recording("rec_P3_take2", "P[0-9]+"), "P3");  // no group: whole match
  EXPECT_THROW(subject_from_recording("___", kHa4mSubjectPattern), SkeletonError);
  EXPECT_THROW(subject_from_recording("IDU001V001", "(["), SkeletonError);
}

TEST(SequenceIo, DepthCameraFrameGoesToZUpFacingPlusY) {
  Pose cam = Pose::Zero();
  cam.row(0) << 0.2, 0.5, 2.0;  // 0.2 m right of, 0.5 m below and 2 m in front of the lens
  CameraMount level;
  level.yaw_deg = 0.0;
  const Pose a = depth_camera_to_z_up(cam, level);
  EXPECT_NEAR(a(0, 0), 0.2, 1e-12);
  EXPECT_NEAR(a(0, 1), 2.0, 1e-12);   // forward
  EXPECT_NEAR(a(0, 2), -0.5, 1e-12);  // below the camera
  CameraMount tilted;  // default yaw 180: the operator facing the camera now faces +y
  tilted.pitch_deg = 30.0;
  tilted.height_m = 1.5;
  cam.row(1) << 0.0, 0.0, 1.0;  // on the optical axis, tilted 30° down
  const Pose b = depth_camera_to_z_up(cam, tilted);
  EXPECT_NEAR(b(1, 0), 0.0, 1e-12);
  EXPECT_NEAR(b(1, 1), -std::cos(30 * M_PI / 180), 1e-12);
  EXPECT_NEAR(b(1, 2), 1.5 - 0.5, 1e-12);
  EXPECT_NEAR(b(0, 0), -0.2, 1e-12);  // the camera's right is the operator's left
  // lengths are kept (a rotation)
  EXPECT_NEAR((b.row(0) - b.row(1)).norm(), (cam.row(0) - cam.row(1)).norm(), 1e-12);
}

TEST(SequenceIo, Ha4mFolderSplitsBySubjectAcrossRecordings) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("harc_ha4m_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  auto write = [&](const std::string& name, double z_mm) {
    std::ofstream o(dir / name);
    for (int f = 0; f < 2; ++f) {
      o << f << " " << f * 33333;
      for (int j = 0; j < kAzureJoints; ++j) o << " 100 -300 " << z_mm << " 2";
      o << "\n";
    }
  };
  write("IDU001V001.txt", 2000);
  write("IDU001V002.txt", 2100);
  write("IDU002V001.txt", 2200);
  std::ofstream(dir / "readme.md") << "not a recording\n";
  const auto seqs = load_ha4m_folder(dir.string());
  fs::remove_all(dir);
  ASSERT_EQ(seqs.size(), 3u);
  EXPECT_EQ(seqs[0].subject, "IDU001");
  EXPECT_EQ(seqs[1].subject, "IDU001");
  EXPECT_EQ(seqs[2].subject, "IDU002");
  EXPECT_EQ(seqs[0].frame_id, "z_up");
  // camera (0.1, -0.3, 2.0) m → level, yaw 180°: (-0.1, -2.0, 0.3)
  EXPECT_NEAR(seqs[0].frames[0].position(kWristR, 0), -0.1, 1e-12);
  EXPECT_NEAR(seqs[0].frames[0].position(kWristR, 1), -2.0, 1e-12);
  EXPECT_NEAR(seqs[0].frames[0].position(kWristR, 2), 0.3, 1e-12);
  // one person's recordings never straddle the split
  const Split sp = split_by_subject(seqs, 2, 1, -1);
  EXPECT_EQ(sp.train.size(), 2u);
  EXPECT_EQ(sp.test.size(), 1u);
  EXPECT_EQ(sp.test[0].subject, "IDU002");
}
