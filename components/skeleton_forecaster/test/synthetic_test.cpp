#include "harc/skeleton/synthetic.hpp"

#include <gtest/gtest.h>

#include <set>

#include "harc/skeleton/dataset.hpp"

using namespace harc::skeleton;

TEST(Synthetic, SameSeedSameDataOtherSeedOtherData) {
  GeneratorConfig g;
  g.seconds_per_session = 5;
  const auto a = generate_session(g, sample_subject(g, 2), 0);
  const auto b = generate_session(g, sample_subject(g, 2), 0);
  ASSERT_EQ(a.frames.size(), 150u);
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    EXPECT_EQ(a.frames[i].position, b.frames[i].position);
  g.seed = 2;
  const auto c = generate_session(g, sample_subject(g, 2), 0);
  EXPECT_GT((a.frames[100].position - c.frames[100].position).norm(), 1e-3);
}

TEST(Synthetic, BodiesAreHumanAndLimbLengthsConstantWithinASubject) {
  GeneratorConfig g;
  g.seconds_per_session = 20;
  g.noise_scale = 0.0;  // clean kinematics
  for (int s = 0; s < 6; ++s) {
    const auto seq = generate_session(g, sample_subject(g, s), 0);
    double lo = 1e9, hi = 0;
    for (const auto& f : seq.frames) {
      const double forearm = (f.position.row(kWristR) - f.position.row(kElbowR)).norm();
      lo = std::min(lo, forearm), hi = std::max(hi, forearm);
      const double height = f.position.row(kHead).z() - f.position.row(kSpineBase).z();
      EXPECT_GT(height, 0.4);
      EXPECT_LT(height, 0.9);
    }
    EXPECT_NEAR(lo, hi, 1e-6) << "subject " << s;
    EXPECT_GT(lo, 0.2);
    EXPECT_LT(lo, 0.32);
  }
}

TEST(Synthetic, HandsMoveAtHumanSpeedsAndSensorsDropJoints) {
  GeneratorConfig g;
  g.seconds_per_session = 60;
  const auto seq = generate_session(g, sample_subject(g, 1), 0);
  double vmax = 0, travel = 0;
  int dropped = 0;
  for (std::size_t i = 1; i < seq.frames.size(); ++i) {
    const double v =
        (seq.frames[i].position.row(kWristR) - seq.frames[i - 1].position.row(kWristR)).norm() * 30;
    if (seq.frames[i].tracking[kWristR] == Tracking::kTracked &&
        seq.frames[i - 1].tracking[kWristR] == Tracking::kTracked)
      vmax = std::max(vmax, v), travel += v / 30;
    for (auto t : seq.frames[i].tracking) dropped += t != Tracking::kTracked;
  }
  EXPECT_GT(vmax, 0.4);   // reaching is brisk
  EXPECT_LT(vmax, 4.0);   // but human
  EXPECT_GT(travel, 10);  // a minute of work moves the hand many metres
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, static_cast<int>(0.1 * 25 * seq.frames.size()));
}

TEST(Synthetic, SplitBySubjectKeepsSubjectsApart) {
  GeneratorConfig g;
  g.subjects = 8;
  g.sessions = 2;
  g.seconds_per_session = 3;
  const Split sp = split_by_subject(generate_dataset(g));
  std::set<std::string> tr, va, te;
  for (const auto& s : sp.train) tr.insert(s.subject);
  for (const auto& s : sp.val) va.insert(s.subject);
  for (const auto& s : sp.test) te.insert(s.subject);
  EXPECT_EQ(tr.size(), 4u);
  EXPECT_EQ(va.size(), 2u);
  EXPECT_EQ(te.size(), 2u);
  for (const auto& s : te) EXPECT_FALSE(tr.count(s) || va.count(s));
  EXPECT_EQ(sp.test.size(), 4u);
}

TEST(Dataset, WindowsSkipLostPersonAndFillDroppedJoints) {
  GeneratorConfig g;
  g.seconds_per_session = 10;
  Sequence s = generate_session(g, sample_subject(g, 0), 0);
  for (int i = 100; i < 110; ++i)
    s.frames[static_cast<std::size_t>(i)].tracking.fill(Tracking::kNotTracked);
  s.frames[50].tracking[kWristL] = Tracking::kNotTracked;
  s.frames[50].position(kWristL, 0) = std::nan("");
  const Dataset d = make_dataset({s}, 1);
  for (const auto& w : d.windows)
    EXPECT_FALSE(w.start + kObserved > 100 && w.start < 110) << w.start;
  EXPECT_TRUE(d.filled[0][50].allFinite());
  EXPECT_EQ(d.filled[0][50].row(kWristL), d.filled[0][49].row(kWristL));
  EXPECT_FALSE(d.valid[0][50][kWristL]);
  EXPECT_GT(d.windows.size(), 100u);
}
