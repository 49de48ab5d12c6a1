#include "harc/skeleton/sequence_io.hpp"

#include <gtest/gtest.h>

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
