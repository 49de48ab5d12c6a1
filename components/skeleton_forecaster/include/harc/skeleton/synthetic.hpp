#pragma once
// Seeded synthetic operator generator: one person seated or standing at a workbench doing an
// HA4M-like assembly cycle (pick parts from bins, place them on a fixture, screw, move the
// product to an output tray) at 30 fps, with per-subject limb lengths, speed, handedness,
// posture and sensor quality, Kinect-like noise and dropped joints, occasional unscripted
// motions (touching the face, stretching, reaching aside, shifting on the chair) and rare
// lost-person bursts. Everything is a pure function of (config, subject index): the same seed
// gives the same data on the same platform.
//
// Kinematics: wrists follow minimum-jerk point-to-point moves with a lift arc while carrying,
// elbows come from two-bone inverse kinematics with an outward-down pole, the torso leans and
// turns towards far targets, the head looks at the active hand's goal.
#include <cstdint>
#include <vector>

#include "harc/skeleton/skeleton.hpp"

namespace harc::skeleton {

struct SubjectProfile {
  int index = 0;
  bool seated = true;
  bool left_handed = false;
  double height_scale = 1.0;    ///< body size, 1 = 1.75 m adult
  double arm_scale = 1.0;       ///< extra arm length factor
  double speed = 1.0;           ///< > 1: slower (duration multiplier)
  double noise_m = 0.005;       ///< white sensor noise σ, m
  double drop_rate = 1.0;       ///< multiplier of the base joint-dropout rate
  double bench_offset_y = 0.0;  ///< how far the person sits from the bench, m
};

struct GeneratorConfig {
  std::uint64_t seed = 1;
  int subjects = 24;
  int sessions = 2;                 ///< sequences per subject
  double seconds_per_session = 90;  ///< s
  double fps = 30.0;
  double unscripted_rate = 0.08;  ///< probability that an unscripted motion follows a step
  double noise_scale = 1.0;       ///< scales every sensor noise and dropout
};

/// Draws the profile of subject `index` (independent of how many subjects are generated).
SubjectProfile sample_subject(const GeneratorConfig& cfg, int index);

/// One session of one subject. subject id "S<index, 2 digits>".
Sequence generate_session(const GeneratorConfig& cfg, const SubjectProfile& subject, int session);

/// Every session of subjects [0, cfg.subjects).
std::vector<Sequence> generate_dataset(const GeneratorConfig& cfg);

/// Subject-wise split: subjects whose index modulo `period` equals `test_slot` go to test,
/// `val_slot` to validation, the rest to training (defaults: 1 in 4 each for test and val).
struct Split {
  std::vector<Sequence> train, val, test;
};
Split split_by_subject(const std::vector<Sequence>& all, int period = 4, int test_slot = 3,
                       int val_slot = 2);

}  // namespace harc::skeleton
