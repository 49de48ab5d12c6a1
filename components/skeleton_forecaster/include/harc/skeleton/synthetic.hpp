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
//
// Two presets (GeneratorConfig::preset):
//  - thesis: the data set of the first results table (one bench layout, fixed cycle order,
//    point-to-point moves, Gaussian noise + drift + dropouts). Unchanged, so that table
//    reproduces.
//  - workcell: harder and closer to HA4M (synthetic_workcell.cpp): a workcell drawn per layout
//    family (bin, fixture and tray positions, table height, camera pose) with the test subjects
//    (index mod 4 = 3) in held-out families only, a varied task order, co-articulated
//    (overlapping, superposed minimum-jerk) and two-handed moves, curved reaches, idle and
//    unscripted motion, head and torso moving on their own, seated/standing × handedness
//    balanced by subject index, and Azure-Kinect-like tracking errors: joint jumps,
//    left/right arm swaps, flapping hand joints, frozen (dropped) frames.
#include <cstdint>
#include <string>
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

enum class Preset { kThesis, kWorkcell };
const char* to_string(Preset p);
/// "thesis" | "workcell". @throws SkeletonError otherwise.
Preset parse_preset(const std::string& s);

struct GeneratorConfig {
  Preset preset = Preset::kThesis;
  std::uint64_t seed = 1;
  int subjects = 24;
  int sessions = 2;                 ///< sequences per subject
  double seconds_per_session = 90;  ///< s
  double fps = 30.0;
  double unscripted_rate = 0.08;  ///< probability that an unscripted motion follows a step
  double noise_scale = 1.0;       ///< scales every sensor noise and dropout
  int workcells = 6;              ///< workcell preset: layout families
  int held_out_workcells = 2;     ///< of them only the test subjects' (the last ones)
};

/// Workcell preset: the layout family of (subject, session). Test subjects (index mod 4 = 3)
/// get one of the last `held_out_workcells` families, everybody else one of the others.
int workcell_of(const GeneratorConfig& cfg, int subject_index, int session);

/// Draws the profile of subject `index` (independent of how many subjects are generated).
SubjectProfile sample_subject(const GeneratorConfig& cfg, int index);

/// One session of one subject. subject id "S<index, 2 digits>"; workcell preset: workcell id
/// "W<family>".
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
