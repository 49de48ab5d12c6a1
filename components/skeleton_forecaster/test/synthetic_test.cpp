#include "harc/skeleton/synthetic.hpp"

#include <gtest/gtest.h>

#include <set>

#include "harc/skeleton/dataset.hpp"
#include "harc/skeleton/error.hpp"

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

namespace {
GeneratorConfig workcell_config(double seconds) {
  GeneratorConfig g;
  g.preset = Preset::kWorkcell;
  g.seconds_per_session = seconds;
  return g;
}
}  // namespace

TEST(SyntheticWorkcell, DeterministicPerSeedAndDifferentFromTheThesisPreset) {
  GeneratorConfig g = workcell_config(6);
  const auto a = generate_session(g, sample_subject(g, 5), 1);
  const auto b = generate_session(g, sample_subject(g, 5), 1);
  ASSERT_EQ(a.frames.size(), 180u);
  for (std::size_t i = 0; i < a.frames.size(); ++i) {
    EXPECT_EQ(a.frames[i].position, b.frames[i].position);
    EXPECT_EQ(a.frames[i].tracking, b.frames[i].tracking);
  }
  EXPECT_EQ(a.workcell, b.workcell);
  g.seed = 2;
  EXPECT_GT(
      (generate_session(g, sample_subject(g, 5), 1).frames[120].position - a.frames[120].position)
          .norm(),
      1e-3);
  GeneratorConfig t = workcell_config(6);
  t.preset = Preset::kThesis;
  EXPECT_GT(
      (generate_session(t, sample_subject(t, 5), 1).frames[120].position - a.frames[120].position)
          .norm(),
      1e-3);
  EXPECT_EQ(parse_preset("workcell"), Preset::kWorkcell);
  EXPECT_THROW(parse_preset("hard"), harc::skeleton::SkeletonError);
}

TEST(SyntheticWorkcell, TestSubjectsWorkInHeldOutWorkcellsAndGroupsAreBalanced) {
  GeneratorConfig g = workcell_config(3);
  g.subjects = 32;
  const Split sp = split_by_subject(generate_dataset(g));
  std::set<std::string> seen, held_out;
  for (const auto* part : {&sp.train, &sp.val})
    for (const auto& s : *part) seen.insert(s.workcell);
  for (const auto& s : sp.test) held_out.insert(s.workcell);
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_EQ(held_out.size(), 2u);
  for (const auto& w : held_out) EXPECT_FALSE(seen.count(w)) << w;
  // seated/standing × handedness: every role of the split has every group equally often
  for (int role = 0; role < 4; ++role) {
    int groups[4] = {};
    for (int i = role; i < g.subjects; i += 4) {
      const SubjectProfile p = sample_subject(g, i);
      ++groups[(p.seated ? 1 : 0) + (p.left_handed ? 2 : 0)];
    }
    for (int k = 0; k < 4; ++k) EXPECT_EQ(groups[k], 2) << "role " << role << " group " << k;
  }
}

TEST(SyntheticWorkcell, TrackingErrorsLikeTheAzureKinect) {
  // Over two minutes: arms swap sides (the left wrist reported right of the right wrist in
  // the body's own frame while the hands are apart), joints jump ≥ 8 cm within a frame while
  // reported tracked, and frames freeze (every joint exactly repeated).
  GeneratorConfig g = workcell_config(120);
  g.noise_scale = 1.0;
  const auto seq = generate_session(g, sample_subject(g, 2), 0);
  int jumps = 0, frozen = 0, swapped = 0;
  for (std::size_t i = 1; i < seq.frames.size(); ++i) {
    const Frame& f = seq.frames[i];
    const Frame& p = seq.frames[i - 1];
    if (f.position == p.position) ++frozen;
    for (int j : {kWristL, kWristR, kHandTipL, kHandTipR})
      if (f.tracking[static_cast<std::size_t>(j)] == Tracking::kTracked &&
          p.tracking[static_cast<std::size_t>(j)] == Tracking::kTracked &&
          (f.position.row(j) - p.position.row(j)).norm() > 0.08)
        ++jumps;
    const Eigen::RowVector3d across = f.position.row(kShoulderR) - f.position.row(kShoulderL);
    const Eigen::RowVector3d across_prev = p.position.row(kShoulderR) - p.position.row(kShoulderL);
    if (across.dot(across_prev) < 0) ++swapped;  // the shoulder line flipped within a frame
  }
  EXPECT_GT(jumps, 3);
  EXPECT_GT(frozen, 3);
  EXPECT_GT(swapped, 0);
  EXPECT_LT(frozen, static_cast<int>(0.05 * seq.frames.size()));
}
