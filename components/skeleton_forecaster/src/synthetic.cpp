#include "harc/skeleton/synthetic.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "harc/skeleton/error.hpp"
#include "synthetic_body.hpp"

namespace harc::skeleton {
namespace {

using namespace synth;

// A wrist move: min-jerk from p0 to p1 over [t0, t1] with a vertical arc `lift`; an optional
// circular "screwing" motion of radius `circle_r` at `circle_hz` superimposed while it lasts.
struct Move {
  double t0, t1;
  Vec3 p0, p1;
  double lift = 0.0;
  double circle_r = 0.0, circle_hz = 0.0;
};

struct HandTrack {
  std::vector<Move> moves;  // sorted, non-overlapping
  Vec3 at(double t, Vec3 rest) const {
    for (const auto& m : moves) {
      if (t < m.t0) break;
      if (t <= m.t1) {
        const double s = (t - m.t0) / std::max(1e-6, m.t1 - m.t0);
        Vec3 p = m.p0 + (m.p1 - m.p0) * min_jerk(s);
        p.z() += m.lift * std::sin(kPi * min_jerk(s));
        if (m.circle_r > 0) {
          const double ph = 2 * kPi * m.circle_hz * (t - m.t0);
          const double env = std::sin(kPi * s);
          p.x() += m.circle_r * env * std::cos(ph);
          p.y() += m.circle_r * env * std::sin(ph);
        }
        return p;
      }
      rest = m.p1;
    }
    return rest;
  }
  Vec3 end_position(Vec3 rest) const { return moves.empty() ? rest : moves.back().p1; }
  double end_time() const { return moves.empty() ? 0.0 : moves.back().t1; }
};

struct Layout {  // workbench in world coordinates (z up, y forward, x right)
  double table_z;
  Vec3 bins[4];
  Vec3 fixture, output, rest_l, rest_r, face;
};

Layout make_layout(const SubjectProfile& s, double root_z, std::mt19937_64& rng) {
  std::normal_distribution<double> j(0.0, 0.015);
  Layout L{};
  L.table_z = s.seated ? 0.74 : 0.95;
  const double y0 = 0.30 + s.bench_offset_y;
  auto on_table = [&](double x, double y, double dz) {
    return Vec3(x + j(rng), y0 + y + j(rng), L.table_z + dz);
  };
  L.bins[0] = on_table(-0.45, 0.30, 0.08);
  L.bins[1] = on_table(-0.25, 0.42, 0.08);
  L.bins[2] = on_table(0.25, 0.42, 0.08);
  L.bins[3] = on_table(0.45, 0.30, 0.08);
  L.fixture = on_table(0.0, 0.22, 0.10);
  L.output = on_table(0.55, 0.05, 0.05);
  L.rest_l = on_table(-0.17, 0.02, 0.04);
  L.rest_r = on_table(0.17, 0.02, 0.04);
  L.face = Vec3(0.0, 0.08, root_z + 0.62 * s.height_scale);
  return L;
}

// Builds the schedule of both wrists plus head/torso events for one session.
struct Schedule {
  HandTrack left, right;
  std::vector<Move> root_shift;                 // p0/p1 as root offsets
  std::vector<std::pair<double, double>> lost;  // person-lost intervals
};

class Planner {
 public:
  Planner(const SubjectProfile& s, const Layout& L, std::mt19937_64& rng, double unscripted)
      : s_(s), L_(L), rng_(rng), unscripted_(unscripted) {}

  Schedule plan(double duration) {
    Schedule sch;
    double t = uni(0.2, 1.0);
    while (t < duration + 3.0) {
      t = assembly_cycle(sch, t);
      t = maybe_unscripted(sch, t);
      t = idle(sch, t, uni(0.3, 1.5));
    }
    return sch;
  }

 private:
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool chance(double p) { return uni(0, 1) < p; }
  HandTrack& dom(Schedule& s) { return s_.left_handed ? s.left : s.right; }
  HandTrack& non(Schedule& s) { return s_.left_handed ? s.right : s.left; }
  Vec3 rest(const HandTrack& h, const Schedule& s) const {
    return &h == &s.left ? L_.rest_l : L_.rest_r;
  }
  Vec3 jitter(Vec3 p, double sd) {
    std::normal_distribution<double> n(0.0, sd);
    return p + Vec3(n(rng_), n(rng_), 0.3 * n(rng_));
  }
  double duration_for(double dist, double base) {
    return s_.speed * uni(0.85, 1.15) * (base + 0.9 * dist);
  }
  // Appends a move of hand h to `goal`, starting no earlier than t; returns its end time.
  double move(HandTrack& h, const Schedule& s, double t, Vec3 goal, double lift,
              double base = 0.35) {
    const Vec3 from = h.end_position(rest(h, s));
    t = std::max(t, h.end_time());
    const double T = duration_for((goal - from).norm(), base);
    h.moves.push_back({t, t + T, from, goal, lift});
    return t + T;
  }
  double dwell(HandTrack& h, const Schedule& s, double t, double T) {
    const Vec3 p = h.end_position(rest(h, s));
    t = std::max(t, h.end_time());
    h.moves.push_back({t, t + T, p, jitter(p, 0.004), 0.0});
    return t + T;
  }
  double pick_place(HandTrack& h, const Schedule& s, double t, Vec3 from, Vec3 to) {
    t = move(h, s, t, jitter(from, 0.02), 0.04);
    t = dwell(h, s, t, s_.speed * uni(0.15, 0.45));  // grasp
    t = move(h, s, t, jitter(to, 0.01), uni(0.06, 0.14), 0.45);
    t = dwell(h, s, t, s_.speed * uni(0.1, 0.35));  // release / insert
    return t;
  }
  double assembly_cycle(Schedule& s, double t) {
    HandTrack& D = dom(s);
    HandTrack& N = non(s);
    int a = static_cast<int>(uni(0, 4)), b = static_cast<int>(uni(0, 4));
    if (b == a) b = (a + 1 + static_cast<int>(uni(0, 3))) % 4;
    // parts on the non-dominant side are sometimes picked by the non-dominant hand
    auto hand_for = [&](int bin) -> HandTrack& {
      const bool left_bin = bin < 2;
      const bool dominant_side = s_.left_handed ? left_bin : !left_bin;
      return (!dominant_side && chance(0.5)) ? N : D;
    };
    HandTrack& h1 = hand_for(a);
    t = pick_place(h1, s, t, L_.bins[a], L_.fixture + Vec3(-0.03, 0, 0));
    if (&h1 != &D) move(h1, s, t, rest(h1, s), 0.02);
    HandTrack& h2 = hand_for(b);
    t = pick_place(h2, s, t, L_.bins[b], L_.fixture + Vec3(0.03, 0, 0.02));
    // screwing: the non-dominant hand holds the part, the dominant hand circles
    const double T_screw = s_.speed * uni(1.5, 3.5);
    t = std::max(
        t, move(N, s, t,
                jitter(L_.fixture + Vec3(s_.left_handed ? 0.06 : -0.06, -0.02, 0.03), 0.01), 0.02));
    t = move(D, s, t, jitter(L_.fixture + Vec3(0, -0.01, 0.06), 0.01), 0.03);
    const Vec3 p = D.end_position(rest(D, s));
    D.moves.push_back(
        {t, t + T_screw, p, jitter(p, 0.005), 0.0, uni(0.01, 0.025), uni(1.0, 2.0) / s_.speed});
    N.moves.push_back(
        {t, t + T_screw, N.end_position(rest(N, s)), N.end_position(rest(N, s)), 0.0});
    t += T_screw;
    move(N, s, t, jitter(rest(N, s), 0.02), 0.02);
    t = pick_place(D, s, t, L_.fixture, L_.output);
    t = move(D, s, t, jitter(rest(D, s), 0.02), 0.02);
    return t;
  }
  double idle(Schedule& s, double t, double T) {
    dwell(s.left, s, t, T);
    dwell(s.right, s, t, T);
    return t + T;
  }
  double maybe_unscripted(Schedule& s, double t) {
    if (!chance(unscripted_)) return t;
    HandTrack& h = chance(0.7) ? dom(s) : non(s);
    const int kind = static_cast<int>(uni(0, 4));
    if (kind == 0) {  // touch the face
      t = move(h, s, t, jitter(L_.face + Vec3(&h == &s.left ? -0.05 : 0.05, 0, 0), 0.02), 0.0);
      t = dwell(h, s, t, uni(0.5, 1.5));
      t = move(h, s, t, rest(h, s), 0.0);
    } else if (kind == 1) {  // reach to a random place aside
      const Vec3 g(uni(-0.7, 0.7), L_.fixture.y() + uni(-0.2, 0.25), L_.table_z + uni(0.0, 0.35));
      t = move(h, s, t, g, 0.05);
      t = dwell(h, s, t, uni(0.2, 0.8));
      t = move(h, s, t, rest(h, s), 0.03);
    } else if (kind == 2) {  // stretch both arms up
      const Vec3 up(0, 0.1, L_.face.z() + 0.35);
      const double t1 = move(s.left, s, t, up + Vec3(-0.25, 0, 0), 0.0);
      const double t2 = move(s.right, s, t, up + Vec3(0.25, 0, 0), 0.0);
      t = std::max(t1, t2);
      idle(s, t, uni(0.4, 1.0));
      t += 1.0;
      t = std::max(move(s.left, s, t, L_.rest_l, 0.0), move(s.right, s, t, L_.rest_r, 0.0));
    } else {  // shift on the chair / step: the whole body moves
      const Vec3 from = s.root_shift.empty() ? Vec3::Zero() : s.root_shift.back().p1;
      const Vec3 to(uni(-0.08, 0.08), uni(-0.06, 0.04), 0.0);
      const double T = uni(0.8, 1.5);
      s.root_shift.push_back({t, t + T, from, to, 0.0});
      t += T;
    }
    return t;
  }

  const SubjectProfile& s_;
  const Layout& L_;
  std::mt19937_64& rng_;
  double unscripted_;
};

Vec3 shift_at(const std::vector<Move>& shifts, double t) {
  Vec3 cur = Vec3::Zero();
  for (const auto& m : shifts) {
    if (t < m.t0) break;
    if (t <= m.t1) return m.p0 + (m.p1 - m.p0) * min_jerk((t - m.t0) / (m.t1 - m.t0));
    cur = m.p1;
  }
  return cur;
}

}  // namespace

const char* to_string(Preset p) { return p == Preset::kThesis ? "thesis" : "workcell"; }

Preset parse_preset(const std::string& s) {
  if (s == "thesis") return Preset::kThesis;
  if (s == "workcell") return Preset::kWorkcell;
  throw SkeletonError("unknown generator preset '" + s + "' (thesis | workcell)");
}

int workcell_of(const GeneratorConfig& cfg, int subject_index, int session) {
  if (cfg.workcells < 2 || cfg.held_out_workcells < 1 || cfg.held_out_workcells >= cfg.workcells)
    throw SkeletonError("generator: need workcells >= 2 and 1 <= held_out_workcells < workcells");
  const int seen = cfg.workcells - cfg.held_out_workcells;
  if (subject_index % 4 == 3) return seen + (subject_index / 4 + session) % cfg.held_out_workcells;
  return (subject_index + 3 * session) % seen;
}

SubjectProfile sample_subject(const GeneratorConfig& cfg, int index) {
  std::mt19937_64 rng(mix(cfg.seed, static_cast<std::uint64_t>(index) * 2 + 1));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SubjectProfile s;
  s.index = index;
  s.seated = u(rng) < 0.6;
  s.left_handed = u(rng) < 0.2;
  s.height_scale = 0.88 + 0.24 * u(rng);
  s.arm_scale = 0.94 + 0.12 * u(rng);
  s.speed = 0.75 + 0.6 * u(rng);
  s.noise_m = cfg.noise_scale * (0.003 + 0.006 * u(rng));
  s.drop_rate = cfg.noise_scale * (0.5 + 1.5 * u(rng));
  s.bench_offset_y = -0.05 + 0.12 * u(rng);
  if (cfg.preset == Preset::kWorkcell) {
    // seated/standing × handedness balanced within every role of the split (index mod 4)
    const int group = (index / 4) % 4;
    s.seated = (group & 1) != 0;
    s.left_handed = (group & 2) != 0;
    s.speed = 0.7 + 0.7 * u(rng);
    s.noise_m = cfg.noise_scale * (0.004 + 0.008 * u(rng));
  }
  return s;
}

Sequence generate_session(const GeneratorConfig& cfg, const SubjectProfile& subj, int session) {
  if (cfg.fps <= 0 || cfg.seconds_per_session <= 0)
    throw SkeletonError("generator: fps and seconds_per_session must be > 0");
  if (cfg.preset == Preset::kWorkcell) return generate_workcell_session(cfg, subj, session);
  std::mt19937_64 rng(mix(mix(cfg.seed, static_cast<std::uint64_t>(subj.index) * 2 + 2),
                          static_cast<std::uint64_t>(session)));
  const Body B = make_body(subj);
  const double root_z = subj.seated ? 0.56 : 0.98 * subj.height_scale;
  const Layout L = make_layout(subj, root_z, rng);
  Planner planner(subj, L, rng, cfg.unscripted_rate);
  const Schedule sch = planner.plan(cfg.seconds_per_session);

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // rare lost-person bursts
  std::vector<std::pair<double, double>> lost;
  for (double t = 5.0; t < cfg.seconds_per_session; t += 1.0)
    if (u01(rng) < 0.004 * cfg.noise_scale) lost.emplace_back(t, t + 0.3 + 1.2 * u01(rng));

  Sequence seq;
  char id[16];
  std::snprintf(id, sizeof id, "S%02d", subj.index);
  seq.subject = id;
  seq.fps = cfg.fps;
  const int n = static_cast<int>(cfg.seconds_per_session * cfg.fps);
  seq.frames.reserve(static_cast<std::size_t>(n));
  KinectSensor sensor(subj, cfg.noise_scale);
  const double sway_f = 0.1 + 0.15 * u01(rng), sway_ph = 6.28 * u01(rng);

  for (int i = 0; i < n; ++i) {
    const double t = i / cfg.fps;
    Vec3 root(0.0, 0.0, root_z);
    root += shift_at(sch.root_shift, t);
    root.x() += (subj.seated ? 0.005 : 0.02) * std::sin(2 * kPi * sway_f * t + sway_ph);
    Vec3 wl = sch.left.at(t, L.rest_l), wr = sch.right.at(t, L.rest_r);
    const Pose P = body_pose(B, subj.seated, root, wl, wr);
    bool is_lost = false;
    for (const auto& [a, b] : lost) is_lost = is_lost || (t >= a && t < b);
    const Frame fr = sensor.measure(P, t, is_lost, rng);
    seq.frames.push_back(fr);
  }
  return seq;
}

std::vector<Sequence> generate_dataset(const GeneratorConfig& cfg) {
  if (cfg.subjects <= 0 || cfg.sessions <= 0)
    throw SkeletonError("generator: subjects and sessions must be > 0");
  std::vector<Sequence> out;
  for (int s = 0; s < cfg.subjects; ++s) {
    const SubjectProfile p = sample_subject(cfg, s);
    for (int k = 0; k < cfg.sessions; ++k) out.push_back(generate_session(cfg, p, k));
  }
  return out;
}

Split split_by_subject(const std::vector<Sequence>& all, int period, int test_slot, int val_slot) {
  if (period < 2) throw SkeletonError("split_by_subject: period must be >= 2");
  // subjects are numbered by order of first appearance so that any id spelling works
  std::vector<std::string> ids;
  Split sp;
  for (const auto& s : all) {
    auto it = std::find(ids.begin(), ids.end(), s.subject);
    const int k = static_cast<int>(it == ids.end() ? (ids.push_back(s.subject), ids.size() - 1)
                                                   : it - ids.begin());
    if (k % period == test_slot) sp.test.push_back(s);
    else if (k % period == val_slot) sp.val.push_back(s);
    else sp.train.push_back(s);
  }
  return sp;
}

}  // namespace harc::skeleton
