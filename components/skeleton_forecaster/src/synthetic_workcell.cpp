// The workcell preset of the synthetic operator (see synthetic.hpp): harder, closer-to-HA4M data.
//
// Wrist paths are superpositions of minimum-jerk submovements (Flash & Hogan 1985; Flash &
// Henis 1991): a new move may start before the previous one has ended, so consecutive moves
// co-articulate instead of stopping at every via point; each submovement may bow sideways
// (curved reach) and lift (carrying). Both hands are planned on their own tracks, so two-handed
// work overlaps in time.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "harc/skeleton/error.hpp"
#include "synthetic_body.hpp"

namespace harc::skeleton::synth {
namespace {

struct Submove {
  double t0, t1;
  Vec3 d;    // displacement
  Vec3 bow;  // sideways bulge at mid-move (curved reach, lift while carrying)
  double circle_r = 0.0, circle_hz = 0.0;
};

// A wrist path: start + Σ_i d_i·mj(s_i) + bow_i·sin(π·mj(s_i)) (+ screwing circles).
struct Track {
  Vec3 start;
  std::vector<Submove> subs;
  Vec3 end;                    // start + Σ d
  double free_at = 0;          // end time of the last submovement
  double last_duration = 0.0;  // its duration
  Vec3 at(double t) const {
    Vec3 p = start;
    for (const auto& m : subs) {
      if (t >= m.t1) {
        p += m.d;
        continue;
      }
      if (t <= m.t0) continue;
      const double s = (t - m.t0) / (m.t1 - m.t0), q = min_jerk(s);
      p += m.d * q + m.bow * std::sin(kPi * q);
      if (m.circle_r > 0) {
        const double ph = 2 * kPi * m.circle_hz * (t - m.t0), env = std::sin(kPi * s);
        p += m.circle_r * env * Vec3(std::cos(ph), std::sin(ph), 0.3 * std::sin(2 * ph));
      }
    }
    return p;
  }
};

struct Workcell {  // world frame as the thesis preset: z up, y forward, x right
  double table_z;
  Vec3 bins[4];
  Vec3 fixture, output, rest_l, rest_r, face, chest;
  double cam_yaw, cam_tilt;  // camera pose: the recording is expressed in a yawed, tilted frame
  Vec3 cam_offset;
};

Workcell make_workcell(const GeneratorConfig& cfg, int family, const SubjectProfile& s,
                       double root_z, std::mt19937_64& rec_rng) {
  std::mt19937_64 rng(mix(cfg.seed ^ 0x5A17C0DEull, static_cast<std::uint64_t>(family)));
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::normal_distribution<double> j(0.0, 0.015);
  Workcell W{};
  W.table_z = (s.seated ? 0.74 : 0.95) + uni(-0.06, 0.06);
  const double y0 = uni(0.20, 0.40) + s.bench_offset_y;
  auto at = [&](double x, double y, double dz) {
    return Vec3(x + j(rec_rng), y0 + y + j(rec_rng), W.table_z + dz + 0.3 * j(rec_rng));
  };
  // four bins on an arc, some raised on a shelf
  double xs[4] = {uni(-0.65, -0.40), uni(-0.35, -0.10), uni(0.10, 0.35), uni(0.40, 0.65)};
  for (int b = 0; b < 4; ++b)
    W.bins[b] = at(xs[b], uni(0.15, 0.50), uni(0.0, 1.0) < 0.3 ? uni(0.20, 0.40) : uni(0.04, 0.12));
  W.fixture = at(uni(-0.15, 0.15), uni(0.12, 0.30), uni(0.05, 0.18));
  const double side = uni(0, 1) < 0.5 ? -1.0 : 1.0;
  W.output = at(side * uni(0.45, 0.70), uni(-0.10, 0.25), uni(0.0, 0.25));
  W.rest_l = at(-0.17, 0.02, 0.04);
  W.rest_r = at(0.17, 0.02, 0.04);
  W.face = Vec3(0.0, 0.08, root_z + 0.62 * s.height_scale);
  W.chest = Vec3(0.0, 0.25, root_z + 0.40 * s.height_scale);
  W.cam_yaw = uni(-0.6, 0.6);
  W.cam_tilt = uni(-0.06, 0.06);
  W.cam_offset = Vec3(uni(-0.4, 0.4), uni(-0.4, 0.4), 0.0);
  return W;
}

class WorkcellPlanner {
 public:
  WorkcellPlanner(const SubjectProfile& s, const Workcell& W, std::mt19937_64& rng,
                  double unscripted)
      : s_(s), W_(W), rng_(rng), unscripted_(unscripted) {
    L_.start = L_.end = W.rest_l;
    R_.start = R_.end = W.rest_r;
  }

  void plan(double duration) {
    double t = uni(0.2, 1.0);
    while (t < duration + 3.0) {
      t = cycle(t);
      t = maybe_unscripted(t);
      t = idle(t, uni(0.2, 2.0));
    }
    std::sort(looks.begin(), looks.end());
  }
  const Track& left() const { return L_; }
  const Track& right() const { return R_; }
  std::vector<Submove> root_shift;               // d as root displacement
  std::vector<std::pair<double, double>> looks;  // head-turn events (t, yaw) — see head_yaw()

 private:
  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool chance(double p) { return uni(0, 1) < p; }
  Track& dom() { return s_.left_handed ? L_ : R_; }
  Track& non() { return s_.left_handed ? R_ : L_; }
  Vec3 rest(const Track& h) const { return &h == &L_ ? W_.rest_l : W_.rest_r; }
  Vec3 jitter(Vec3 p, double sd) {
    std::normal_distribution<double> n(0.0, sd);
    return p + Vec3(n(rng_), n(rng_), 0.3 * n(rng_));
  }
  // Appends a submovement of h to `goal`, starting no earlier than t and, when co-articulated,
  // before the previous one has finished (overlap = fraction of the previous duration).
  double move(Track& h, double t, Vec3 goal, double lift, double base = 0.35, double overlap = 0.0,
              double curve = 0.0) {
    const Vec3 d = goal - h.end;
    const double dist = d.norm();
    const double T = s_.speed * uni(0.8, 1.25) * (base + 0.9 * dist);
    const double t0 = std::max(t, h.free_at - overlap * h.last_duration);
    Vec3 side = d.cross(Vec3::UnitZ());
    side = side.norm() > 1e-6 ? side.normalized() : Vec3::UnitX();
    const Vec3 bow = Vec3(0, 0, lift) + side * (curve * dist * uni(-1.0, 1.0));
    h.subs.push_back({t0, t0 + T, d, bow});
    h.end = goal;
    h.free_at = std::max(h.free_at, t0 + T);
    h.last_duration = T;
    return t0 + T;
  }
  double dwell(Track& h, double t, double T) {
    t = std::max(t, h.free_at);
    h.subs.push_back({t, t + T, jitter(Vec3::Zero(), 0.004), Vec3::Zero()});
    h.end += h.subs.back().d;
    h.free_at = t + T;
    h.last_duration = T;
    return t + T;
  }
  double overlap() { return chance(0.6) ? uni(0.1, 0.45) : 0.0; }
  double pick_place(Track& h, double t, Vec3 from, Vec3 to) {
    t = move(h, t, jitter(from, 0.02), 0.04, 0.35, overlap(), 0.25);
    t = dwell(h, t, s_.speed * uni(0.1, 0.45));  // grasp
    t = move(h, t, jitter(to, 0.01), uni(0.04, 0.18), 0.45, chance(0.4) ? uni(0.0, 0.2) : 0.0, 0.2);
    return dwell(h, t, s_.speed * uni(0.05, 0.35));  // release / insert
  }
  Track& hand_for(int bin) {
    const bool left_bin = W_.bins[bin].x() < 0;
    const bool dominant_side = s_.left_handed ? left_bin : !left_bin;
    return (!dominant_side && chance(0.6)) ? non() : dom();
  }
  double cycle(double t) {
    int parts[4] = {0, 1, 2, 3};
    std::shuffle(parts, parts + 4, rng_);
    const int n_parts = chance(0.5) ? 2 : 3;
    for (int k = 0; k < n_parts; ++k) {
      const Vec3 slot = W_.fixture + Vec3(0.03 * (k - 1), 0, 0.015 * k);
      if (k + 1 < n_parts && chance(0.35)) {  // two-handed: both hands fetch at once
        const int a = parts[k], b = parts[k + 1];
        Track& ha = W_.bins[a].x() < W_.bins[b].x() ? L_ : R_;
        Track& hb = &ha == &L_ ? R_ : L_;
        const double ta = pick_place(ha, t, W_.bins[a], slot + Vec3(-0.03, 0, 0));
        const double tb = pick_place(hb, t + uni(0.0, 0.3), W_.bins[b], slot + Vec3(0.03, 0, 0.01));
        t = std::min(ta, tb) - uni(0.0, 0.2);
        ++k;
        continue;
      }
      Track& h = hand_for(parts[k]);
      t = pick_place(h, t, W_.bins[parts[k]], slot);
      if (&h != &dom()) move(h, t, jitter(rest(h), 0.03), 0.02, 0.35, 0.3);
    }
    if (chance(0.75)) {  // screw or press: the other hand holds
      const double T = s_.speed * uni(1.0, 3.5);
      t = std::max(
          t, move(non(), t,
                  jitter(W_.fixture + Vec3(s_.left_handed ? 0.06 : -0.06, -0.02, 0.03), 0.01), 0.02,
                  0.35, overlap()));
      t = move(dom(), t, jitter(W_.fixture + Vec3(0, -0.01, 0.06), 0.01), 0.03, 0.35, overlap());
      const bool press = chance(0.3);
      dom().subs.push_back({t, t + T, jitter(Vec3::Zero(), 0.004), Vec3::Zero(),
                            press ? uni(0.01, 0.02) : uni(0.01, 0.03),
                            (press ? uni(2.0, 3.0) : uni(0.8, 2.2)) / s_.speed});
      dom().end += dom().subs.back().d;
      dom().free_at = t + T;
      dom().last_duration = T;
      non().free_at = std::max(non().free_at, t + T);
      t += T;
    }
    if (chance(0.25)) {  // inspect: both hands lift the product towards the face and turn it
      const Vec3 look = W_.chest + Vec3(0, 0.05, 0.12);
      const double t1 = move(L_, t, look + Vec3(-0.08, 0, 0), 0.02, 0.4, 0.2, 0.15);
      const double t2 = move(R_, t, look + Vec3(0.08, 0, 0), 0.02, 0.4, 0.2, 0.15);
      t = std::max(t1, t2);
      t = std::max(dwell(L_, t, uni(0.5, 1.5)), dwell(R_, t, 0.0));
      R_.free_at = L_.free_at;
      looks.emplace_back(t - 1.0, 0.0);
    }
    if (chance(0.3)) {  // two-handed carry to the output tray
      const double t1 =
          pick_place(L_, t, W_.fixture + Vec3(-0.08, 0, 0), W_.output + Vec3(-0.10, 0, 0));
      const double t2 =
          pick_place(R_, t, W_.fixture + Vec3(0.08, 0, 0), W_.output + Vec3(0.10, 0, 0));
      t = std::max(t1, t2);
      move(L_, t, jitter(W_.rest_l, 0.03), 0.02, 0.35, overlap(), 0.2);
      t = move(R_, t, jitter(W_.rest_r, 0.03), 0.02, 0.35, overlap(), 0.2);
    } else {
      Track& c = (W_.output.x() < 0) == s_.left_handed || chance(0.7) ? dom() : non();
      t = pick_place(c, t, W_.fixture, W_.output);
      if (&c != &dom()) move(dom(), t, jitter(rest(dom()), 0.03), 0.02, 0.35, overlap());
      t = move(c, t, jitter(rest(c), 0.03), 0.02, 0.35, overlap(), 0.3);
    }
    looks.emplace_back(t, uni(-0.5, 0.5));
    return t;
  }
  double idle(double t, double T) {
    // idle is not still: small fidgets of either hand
    const double end = t + T;
    for (Track* h : {&L_, &R_}) {
      double tt = std::max(t, h->free_at);
      while (tt < end) {
        const double d = uni(0.3, 1.2);
        if (chance(0.5)) move(*h, tt, jitter(rest(*h), 0.025), 0.0, 0.25);
        else dwell(*h, tt, d);
        tt = h->free_at;
      }
    }
    return end;
  }
  double maybe_unscripted(double t) {
    if (!chance(unscripted_)) return t;
    Track& h = chance(0.7) ? dom() : non();
    const int kind = static_cast<int>(uni(0, 7));
    if (kind == 0) {  // touch the face / scratch the head
      const Vec3 g = W_.face + Vec3(&h == &L_ ? -0.05 : 0.05, 0, chance(0.3) ? 0.12 : 0.0);
      t = move(h, t, jitter(g, 0.02), 0.0, 0.35, overlap(), 0.3);
      t = dwell(h, t, uni(0.5, 2.0));
      t = move(h, t, rest(h), 0.0, 0.35, 0.0, 0.2);
    } else if (kind == 1) {  // reach to a random place aside, curved
      const Vec3 g(uni(-0.8, 0.8), W_.fixture.y() + uni(-0.3, 0.35), W_.table_z + uni(-0.1, 0.45));
      t = move(h, t, g, 0.08, 0.35, overlap(), 0.5);
      t = dwell(h, t, uni(0.2, 0.8));
      t = move(h, t, rest(h), 0.05, 0.35, 0.2, 0.4);
    } else if (kind == 2) {  // stretch both arms up
      const Vec3 up(0, 0.1, W_.face.z() + 0.35);
      t = std::max(move(L_, t, up + Vec3(-0.25, 0, 0), 0.0),
                   move(R_, t, up + Vec3(0.25, 0, 0), 0.0));
      t = std::max(dwell(L_, t, uni(0.4, 1.0)), dwell(R_, t, 0.5));
      t = std::max(move(L_, t, W_.rest_l, 0.0), move(R_, t, W_.rest_r, 0.0));
    } else if (kind == 3) {  // shift on the chair / a step aside
      const double r = s_.seated ? 0.08 : 0.2;
      Vec3 to(uni(-r, r), uni(-0.06, 0.05), 0.0);
      Vec3 from = Vec3::Zero();
      for (const auto& m : root_shift) from += m.d;
      const double T = uni(0.8, 1.8);
      root_shift.push_back({t, t + T, to - from, Vec3::Zero()});
      t += T;
    } else if (kind == 4) {  // arms crossed for a while
      const double T = uni(1.5, 4.0);
      const Vec3 c = W_.chest + Vec3(0, -0.12, -0.05);
      t = std::max(move(L_, t, c + Vec3(0.10, 0, 0), 0.0, 0.4, 0.0, 0.2),
                   move(R_, t, c + Vec3(-0.10, 0, 0.02), 0.0, 0.4, 0.0, 0.2));
      t = std::max(dwell(L_, t, T), dwell(R_, t, T));
      t = std::max(move(L_, t, W_.rest_l, 0.0), move(R_, t, W_.rest_r, 0.0));
    } else if (kind == 5) {  // talking: both hands gesture in front of the chest
      const double T = uni(1.5, 4.0);
      t = std::max(move(L_, t, W_.chest + Vec3(-0.15, 0, -0.08), 0.0),
                   move(R_, t, W_.chest + Vec3(0.15, 0, -0.08), 0.0));
      for (Track* k : {&L_, &R_}) {
        k->subs.push_back(
            {t, t + T, jitter(Vec3::Zero(), 0.01), Vec3::Zero(), uni(0.02, 0.06), uni(0.8, 2.0)});
        k->end += k->subs.back().d;
        k->free_at = t + T;
        k->last_duration = T;
      }
      t += T;
      looks.emplace_back(t - T, uni(-0.8, 0.8));
      t = std::max(move(L_, t, W_.rest_l, 0.0), move(R_, t, W_.rest_r, 0.0));
    } else {  // look around (head only), hands still
      looks.emplace_back(t, uni(-0.9, 0.9));
      t += uni(0.8, 2.5);
      looks.emplace_back(t, 0.0);
    }
    return t;
  }

  const SubjectProfile& s_;
  const Workcell& W_;
  std::mt19937_64& rng_;
  double unscripted_;
  Track L_, R_;
};

// Head yaw target: the last look event's yaw, approached with a 0.25 s first-order lag.
double head_yaw_target(const std::vector<std::pair<double, double>>& looks, double t) {
  double y = 0.0;
  for (const auto& [t0, yaw] : looks) {
    if (t0 > t) break;
    y = yaw;
  }
  return y;
}

// Azure-Kinect-like tracking errors on top of the thesis preset's noise model.
class AzureErrors {
 public:
  explicit AzureErrors(double rate) : rate_(rate) {}
  void apply(Frame& f, std::mt19937_64& rng) {
    auto u = [&] { return std::uniform_real_distribution<double>(0.0, 1.0)(rng); };
    std::normal_distribution<double> n(0.0, 1.0);
    // frozen (dropped) frame: the tracker repeats its previous output
    if (frozen_ == 0 && u() < 0.004 * rate_) frozen_ = 1 + static_cast<int>(3 * u());
    if (frozen_ > 0 && have_prev_) {
      --frozen_;
      const double t = f.t;
      f = prev_;
      f.t = t;
      return;
    }
    // left/right swap of both arms (the tracker confuses the sides)
    if (swap_ == 0 && u() < 0.0015 * rate_) swap_ = 5 + static_cast<int>(25 * u());
    if (swap_ > 0) {
      --swap_;
      const int pairs[7][2] = {
          {kShoulderL, kShoulderR}, {kElbowL, kElbowR}, {kWristL, kWristR}, {kHandL, kHandR},
          {kHandTipL, kHandTipR},   {kThumbL, kThumbR}, {kHipL, kHipR}};
      for (const auto& p : pairs) {
        const Eigen::RowVector3d a = f.position.row(p[0]);
        f.position.row(p[0]) = f.position.row(p[1]);
        f.position.row(p[1]) = a;
      }
    }
    // joint jumps: a distal joint snaps away for a few frames, still reported tracked
    const int distal[6] = {kWristL, kWristR, kHandTipL, kHandTipR, kElbowL, kElbowR};
    for (int k = 0; k < 6; ++k) {
      if (jump_left_[k] == 0 && u() < 0.0015 * rate_) {
        jump_left_[k] = 1 + static_cast<int>(5 * u());
        jump_[k] = Eigen::RowVector3d(n(rng), n(rng), n(rng)).normalized() * (0.08 + 0.17 * u());
      }
      if (jump_left_[k] > 0) --jump_left_[k], f.position.row(distal[k]) += jump_[k];
    }
    // flapping hands: hand, tip and thumb flip to the wrong side of the wrist every 1–3 frames
    for (int side = 0; side < 2; ++side) {
      if (flap_left_[side] == 0 && u() < 0.004 * rate_)
        flap_left_[side] = 15 + static_cast<int>(45 * u());
      if (flap_left_[side] == 0) continue;
      --flap_left_[side];
      if (--flap_phase_[side] <= 0)
        flap_phase_[side] = 1 + static_cast<int>(3 * u()), flipped_[side] = !flipped_[side];
      if (!flipped_[side]) continue;
      const int w = side ? kWristR : kWristL;
      const int hand[2][3] = {{kHandL, kHandTipL, kThumbL}, {kHandR, kHandTipR, kThumbR}};
      for (int j : hand[side]) {
        f.position.row(j) = 2 * f.position.row(w) - f.position.row(j) +
                            0.02 * Eigen::RowVector3d(n(rng), n(rng), n(rng));
        if (u() < 0.5) f.tracking[static_cast<std::size_t>(j)] = Tracking::kInferred;
      }
    }
    prev_ = f;
    have_prev_ = true;
  }

 private:
  double rate_;
  int frozen_ = 0, swap_ = 0;
  int jump_left_[6] = {};
  Eigen::RowVector3d jump_[6];
  int flap_left_[2] = {}, flap_phase_[2] = {};
  bool flipped_[2] = {};
  Frame prev_;
  bool have_prev_ = false;
};

Vec3 shift_of(const std::vector<Submove>& shifts, double t) {
  Vec3 p = Vec3::Zero();
  for (const auto& m : shifts) {
    if (t >= m.t1) p += m.d;
    else if (t > m.t0) p += m.d * min_jerk((t - m.t0) / (m.t1 - m.t0));
  }
  return p;
}

}  // namespace

Sequence generate_workcell_session(const GeneratorConfig& cfg, const SubjectProfile& subj,
                                   int session) {
  std::mt19937_64 rng(
      mix(mix(cfg.seed ^ 0xC0FFEEull, static_cast<std::uint64_t>(subj.index) * 2 + 2),
          static_cast<std::uint64_t>(session)));
  const int family = workcell_of(cfg, subj.index, session);
  const Body B = make_body(subj);
  const double root_z = subj.seated ? 0.56 : 0.98 * subj.height_scale;
  const Workcell W = make_workcell(cfg, family, subj, root_z, rng);
  WorkcellPlanner planner(subj, W, rng, 0.25 * cfg.unscripted_rate / 0.08);
  planner.plan(cfg.seconds_per_session);

  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<std::pair<double, double>> lost;
  for (double t = 5.0; t < cfg.seconds_per_session; t += 1.0)
    if (u01(rng) < 0.004 * cfg.noise_scale) lost.emplace_back(t, t + 0.3 + 1.2 * u01(rng));

  Sequence seq;
  char id[16];
  std::snprintf(id, sizeof id, "S%02d", subj.index);
  seq.subject = id;
  seq.workcell = "W" + std::to_string(family);
  seq.frame_id = "z_up";
  seq.fps = cfg.fps;
  const int n = static_cast<int>(cfg.seconds_per_session * cfg.fps);
  seq.frames.reserve(static_cast<std::size_t>(n));
  KinectSensor sensor(subj, cfg.noise_scale);
  AzureErrors errors(cfg.noise_scale);
  const Eigen::Matrix3d cam =
      (Eigen::AngleAxisd(W.cam_yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(W.cam_tilt, Vec3::UnitX()))
          .toRotationMatrix();
  const double sway_f = 0.1 + 0.15 * u01(rng), sway_ph = 6.28 * u01(rng);
  double head = 0.0, lean = 0.0, turn = 0.0;  // posture not explained by the hands
  for (int i = 0; i < n; ++i) {
    const double t = i / cfg.fps;
    Vec3 root(0.0, 0.0, root_z);
    root += shift_of(planner.root_shift, t);
    root.x() += (subj.seated ? 0.008 : 0.025) * std::sin(2 * kPi * sway_f * t + sway_ph);
    head += (head_yaw_target(planner.looks, t) - head) / (0.25 * cfg.fps);
    lean = 0.995 * lean + 0.004 * n01(rng);  // slow AR(1) slouching / leaning, ≈ ±0.06 rad
    turn = 0.995 * turn + 0.004 * n01(rng);
    PostureExtras x;
    x.lean = lean + 1e-12, x.yaw = turn + 1e-12, x.head_yaw = head + 1e-12;
    const Pose P = body_pose(B, subj.seated, root, planner.left().at(t), planner.right().at(t), x);
    bool is_lost = false;
    for (const auto& [a, b] : lost) is_lost = is_lost || (t >= a && t < b);
    Frame fr = sensor.measure(P, t, is_lost, rng);
    if (!is_lost) errors.apply(fr, rng);
    fr.position = (fr.position * cam.transpose()).rowwise() + W.cam_offset.transpose();
    seq.frames.push_back(fr);
  }
  return seq;
}

}  // namespace harc::skeleton::synth
