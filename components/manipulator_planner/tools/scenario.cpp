#include "scenario.hpp"

#include "harc/manipulator_planner/collision.hpp"
#include "harc/manipulator_planner/planner_factory.hpp"
#include "harc/manipulator_planner/planner_loop.hpp"
#include "harc/manipulator_planner/speed_separation.hpp"

#include <harc/base/error.hpp>
#include <harc/skeleton/gmm_forecaster.hpp>
#include <harc/skeleton/online.hpp>
#include <harc/skeleton/synthetic.hpp>
#include <harc/ur/tcp.hpp>
#include <harc/ur/ur_driver.hpp>
#include <harc/ur_sim/ur_controller_sim.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

namespace harc::manipulator_planner::scenario {
namespace {

using namespace std::chrono;
namespace sk = harc::skeleton;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kCycle = 0.002;  // e-Series controller period, s

Duration mono() { return duration_cast<Duration>(steady_clock::now().time_since_epoch()); }

/// The surprise: the right arm reaches to `target` at v_h, holds, withdraws.
struct Surprise {
  double start = -1, travel = 0, hold = 1.5;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d hand_at_start = Eigen::Vector3d::Zero();
  double weight(double t) const {
    if (start < 0 || t < start) return 0.0;
    const double s = t - start;
    if (s < travel) return s / travel;
    if (s < travel + hold) return 1.0;
    return std::max(0.0, 1.0 - (s - travel - hold) / travel);
  }
};

void apply_surprise(const Surprise& sp, double t, sk::Frame* f) {
  const double w = sp.weight(t);
  if (w <= 0.0) return;
  auto row = [&](int j) -> Eigen::Vector3d { return f->position.row(j).transpose(); };
  const Eigen::Vector3d hand = row(sk::kHandR);
  for (int j : {sk::kWristR, sk::kHandR, sk::kHandTipR, sk::kThumbR}) {
    const Eigen::Vector3d moved = sp.target + (row(j) - hand);
    f->position.row(j) = ((1 - w) * row(j) + w * moved).transpose();
    f->tracking[static_cast<std::size_t>(j)] = sk::Tracking::kTracked;
  }
  // Lean: the shoulder comes 0.1 m forward, the elbow half way between shoulder and hand.
  Eigen::Vector3d shoulder = row(sk::kShoulderR) + w * Eigen::Vector3d(0, 0.1, 0);
  f->position.row(sk::kShoulderR) = shoulder.transpose();
  const Eigen::Vector3d elbow_reach = 0.5 * (shoulder + sp.target) + Eigen::Vector3d(0, 0, -0.08);
  f->position.row(sk::kElbowR) = ((1 - w) * row(sk::kElbowR) + w * elbow_reach).transpose();
}

sk::RawSkeleton raw_of(const sk::Frame& f, Time stamp, bool* tracked) {
  sk::RawSkeleton r;
  r.stamp = stamp;
  bool any = false;
  for (int j = 0; j < sk::kJoints; ++j) {
    r.positions.push_back({f.position(j, 0), f.position(j, 1), f.position(j, 2)});
    r.tracking.push_back(static_cast<int>(f.tracking[static_cast<std::size_t>(j)]));
    any = any || f.tracking[static_cast<std::size_t>(j)] == sk::Tracking::kTracked;
  }
  r.person_tracked = any;
  *tracked = any;
  return r;
}

SkeletonForecast forecast_of(const sk::Forecast& f, Time stamp) {
  SkeletonForecast out;
  out.stamp = stamp;
  out.dt = 1.0 / 30.0;
  for (std::size_t h = 0; h < f.hypotheses.size(); ++h) {
    ForecastHypothesis fh;
    fh.probability = f.probabilities[h];
    fh.frames = f.hypotheses[h];
    out.hypotheses.push_back(std::move(fh));
  }
  return out;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(idx));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

/// The arm: the simulator and the bridge's driver connected on the wall clock (program
/// fetched, reverse interface up, state streaming), then handed over to lockstep.
struct Arm {
  std::unique_ptr<ur_sim::UrControllerSim> sim;
  std::unique_ptr<ur::UrDriver> driver;
  Duration now{0};
  Joints q{};

  explicit Arm(const Joints& home) {
    const uint16_t sender = ur::net::Listener::bind("127.0.0.1", 0).port();
    ur_sim::SimConfig sc;
    sc.rtde_port = 0;
    sc.primary_port = 0;
    sc.secondary_port = 0;
    sc.script_sender_port = sender;
    sc.fetch_retry = milliseconds(50);
    sc.initial_q = home;
    sim = std::make_unique<ur_sim::UrControllerSim>(sc);
    ur::UrDriverConfig dc;
    dc.rtde_port = sim->rtde_port();
    dc.primary_port = sim->primary_port();
    dc.secondary_port = sim->secondary_port();
    dc.reverse_port = 0;
    dc.script_sender_port = sender;
    dc.trajectory_port = 0;
    dc.script_command_port = 0;
    dc.supervisor.read_timeout_ms = 100;
    driver = std::make_unique<ur::UrDriver>(dc);
    sim->start();
    const auto deadline = steady_clock::now() + seconds(15);
    bool streaming = false;
    while (steady_clock::now() < deadline) {
      const auto r = driver->poll(microseconds(2000), mono());
      if (!r.states.empty()) {
        const auto& aq = r.states.back().state.actual_q;
        std::copy(aq.begin(), aq.end(), q.begin());
        streaming = true;
      }
      if (streaming && driver->status().program_connected) break;
    }
    sim->stop();
    if (!streaming || !driver->status().program_connected)
      throw IoError("planner_scenario: the UR simulator and driver did not connect within 15 s");
    now = mono();
  }
  /// One controller cycle, then the driver reads it. @return a state was read
  bool cycle() {
    now += duration_cast<Duration>(duration<double>(kCycle));
    sim->step(now);
    const auto r = driver->process(now);
    if (r.states.empty()) return false;
    const auto& aq = r.states.back().state.actual_q;
    std::copy(aq.begin(), aq.end(), q.begin());
    return true;
  }
};

EpisodeMetrics run_episode(const ScenarioConfig& c, const Cell& cell,
                           const CollisionChecker& checker, const sk::Forecaster& method,
                           std::uint64_t seed) {
  EpisodeMetrics m;
  m.seed = seed;
  sk::GeneratorConfig g;
  g.seed = seed;
  g.seconds_per_session = c.max_episode_s + 5.0;
  const int subject = 3 + 4 * static_cast<int>(seed % 8);  // held-out test subjects
  const sk::Sequence seq = sk::generate_session(g, sk::sample_subject(g, subject), 0);

  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + 17);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Surprise sp;
  if (c.surprise) {
    sp.start = 2.0 + 10.0 * u01(rng);
    // Beyond the person's working area (y ≤ 0.85 m in both cells) into the robot's side,
    // up to the shared fixture's row.
    sp.target =
        Eigen::Vector3d(-0.35 + 0.7 * u01(rng), 0.85 + 0.20 * u01(rng), 0.85 + 0.1 * u01(rng));
    m.surprise_at_s = sp.start;
  }

  PlannerSetup setup;
  setup.cell_file = c.cell_file;
  setup.cache_dir = c.cache_dir;
  setup.seed = static_cast<std::uint32_t>(seed);
  PlannerLoopConfig lc;
  lc.plan_budget = duration<double>(c.plan_budget_s);
  lc.ssm.planning_band_m = c.planning_band_m;
  lc.ssm.planning_near_s = c.planning_near_s;
  setup.ssm = lc.ssm;
  NamedPlanner named = make_planner(c.planner, cell, checker, setup);
  named.traits.retreats = named.traits.retreats && c.retreat;
  PlannerLoop loop(cell, checker, *named.planner, named.traits, lc);
  sk::OnlineForecaster online(method);
  const HumanModelConfig truth_model;
  sk::TrackingStates all_tracked;
  all_tracked.fill(sk::Tracking::kTracked);
  const SsmConfig ssm;

  Arm arm(cell.home);
  const int legs_needed = 2 * c.tasks;
  int last_frame = -1;
  sk::Frame frame;
  Joints prev_q = arm.q;
  double prev_sep = kInf;
  m.min_separation_m = kInf;
  std::int64_t steps = 0;
  LoopStatus status;
  const std::int64_t max_steps = static_cast<std::int64_t>(c.max_episode_s / kCycle);
  for (; steps < max_steps; ++steps) {
    const double t = static_cast<double>(steps) * kCycle;
    const bool have_state = arm.cycle();
    const Time now(arm.now.count());
    if (have_state) loop.on_joint_state(now, arm.q);
    // The operator at 30 Hz.
    const int fi = static_cast<int>(std::floor(t * 30.0));
    if (fi != last_frame && static_cast<std::size_t>(fi) < seq.frames.size()) {
      last_frame = fi;
      frame = seq.frames[static_cast<std::size_t>(fi)];
      if (fi == 0 || sp.start < 0 || t < sp.start)
        sp.hand_at_start = frame.position.row(sk::kHandR);
      if (sp.start >= 0 && sp.travel == 0 && t >= sp.start)
        sp.travel = std::max(0.2, (sp.target - sp.hand_at_start).norm() / ssm.human_speed_m_s);
      apply_surprise(sp, t, &frame);
      bool tracked = false;
      const sk::RawSkeleton raw = raw_of(frame, now, &tracked);
      ObservedSkeleton obs;
      obs.position = frame.position;
      obs.tracking = frame.tracking;
      loop.on_skeleton(now, obs, tracked);
      sk::Forecast f;
      if (online.push(raw, &f) == sk::OnlineStatus::kForecast)
        loop.on_forecast(forecast_of(f, now));
    }
    const LoopOutput out = loop.step(now, kCycle);
    status = out.status;
    if (out.setpoint)
      arm.driver->servo(std::vector<double>(out.setpoint->begin(), out.setpoint->end()), arm.now);

    // Ground truth: the simulator's arm against the played person.
    // The played pose is the person: no inflation for joints the simulated sensor dropped.
    const auto person = body_capsules(frame.position, all_tracked, truth_model);
    const double sep = last_frame >= 0 ? checker.distance_to_human(arm.q, person).distance : kInf;
    Joints qd{};
    double fastest = 0;
    for (std::size_t j = 0; j < 6; ++j) {
      qd[j] = (arm.q[j] - prev_q[j]) / kCycle;
      fastest = std::max(fastest, std::abs(qd[j]));
    }
    prev_q = arm.q;
    const double sp_now = protective_separation(cell.arm, arm.q, qd, ssm).total_m;
    m.min_separation_m = std::min(m.min_separation_m, sep);
    const bool moving = fastest > 1e-3;
    if (sep <= 0.0) {
      m.contact_time_s += kCycle;
      if (prev_sep > 0.0) {
        ++m.collisions;
        if (moving) ++m.collisions_moving;
      }
    }
    prev_sep = sep;
    if (moving && sep < sp_now) m.time_below_sp_s += kCycle;
    if (!moving && !status.dwelling) m.idle_time_s += kCycle;
    if (std::getenv("HARC_SCENARIO_TRACE") && steps % 250 == 0)
      std::fprintf(stderr,
                   "t %.1f leg %s legs %lld mode %s sep(loop) %.3f sep(true) %.3f Sp %.3f scale "
                   "%.2f person %zu\n",
                   t, status.leg.c_str(), static_cast<long long>(status.legs_completed),
                   to_string(status.mode), status.separation_m, sep, status.protective_m,
                   status.ssm_scale, loop.person_capsules().size());
    if (steps % 10 == 0) {
      m.t.push_back(t);
      m.separation.push_back(std::isfinite(sep) ? sep : -1.0);
      m.protective.push_back(sp_now);
      m.tcp.push_back(cell.arm.tcp_in_world(arm.q).translation());
      m.hand_left.push_back(frame.position.row(sk::kHandL).transpose());
      m.hand_right.push_back(frame.position.row(sk::kHandR).transpose());
    }
    if (status.legs_completed >= legs_needed) break;
  }
  m.completion_time_s = static_cast<double>(steps) * kCycle;
  m.tasks_completed =
      static_cast<int>(std::min<std::int64_t>(status.legs_completed, legs_needed) / 2);
  m.stops = loop.executor_counters().protective_stops;
  m.slowdowns = loop.executor_counters().slowdowns;
  m.replan_halts = status.replan_halts;
  m.replan_splices = status.replan_splices;
  m.retreats = status.retreats;
  m.plans = status.plans;
  m.plan_failures = status.plan_failures;
  for (double s : loop.plan_latencies_s()) m.plan_ms.push_back(s * 1e3);
  return m;
}

void json_number(std::ostringstream& o, double v) {
  if (std::isfinite(v)) o << v;
  else o << "null";
}

}  // namespace

Summary run(const ScenarioConfig& c) {
  const Cell cell = load_cell(c.cell_file);
  const CollisionChecker checker(cell);
  const auto method = sk::GmmForecaster::load(c.gmm_model);
  Summary s;
  s.min_separation_m = kInf;
  std::vector<double> all_ms;
  double completion_sum = 0;
  int completed_episodes = 0;
  for (int e = 0; e < c.episodes; ++e) {
    EpisodeMetrics m =
        run_episode(c, cell, checker, *method, c.seed + static_cast<std::uint64_t>(e));
    s.collisions += m.collisions;
    s.collisions_moving += m.collisions_moving;
    s.min_separation_m = std::min(s.min_separation_m, m.min_separation_m);
    s.time_below_sp_s += m.time_below_sp_s;
    s.idle_time_s += m.idle_time_s;
    s.stops += m.stops;
    s.retreats += m.retreats;
    s.slowdowns += m.slowdowns;
    s.tasks_completed += m.tasks_completed;
    if (m.tasks_completed == c.tasks) {
      completion_sum += m.completion_time_s;
      ++completed_episodes;
    }
    all_ms.insert(all_ms.end(), m.plan_ms.begin(), m.plan_ms.end());
    s.episodes.push_back(std::move(m));
  }
  s.completion_time_s = completed_episodes ? completion_sum / completed_episodes : 0.0;
  s.replan_p50_ms = percentile(all_ms, 0.5);
  s.replan_p99_ms = percentile(all_ms, 0.99);
  return s;
}

std::string to_json(const ScenarioConfig& c, const Summary& s) {
  std::ostringstream o;
  o << std::setprecision(6);
  o << "{\n  \"planner\": \"" << c.planner << "\",\n  \"seed\": " << c.seed
    << ",\n  \"surprise\": " << (c.surprise ? "true" : "false")
    << ",\n  \"tasks_per_episode\": " << c.tasks << ",\n  \"episodes\": " << s.episodes.size()
    << ",\n  \"collisions\": " << s.collisions
    << ",\n  \"collisions_moving\": " << s.collisions_moving << ",\n  \"min_separation_m\": ";
  json_number(o, s.min_separation_m);
  o << ",\n  \"time_below_sp_s\": " << s.time_below_sp_s << ",\n  \"stops\": " << s.stops
    << ",\n  \"slowdowns\": " << s.slowdowns << ",\n  \"retreats\": " << s.retreats
    << ",\n  \"planning_band_m\": " << c.planning_band_m
    << ",\n  \"retreat\": " << (c.retreat ? "true" : "false") << ",\n  \"planning_near_s\": ";
  json_number(o, c.planning_near_s);
  o << ",\n  \"idle_time_s\": " << s.idle_time_s
    << ",\n  \"completion_time_s\": " << s.completion_time_s
    << ",\n  \"replan_p50_ms\": " << s.replan_p50_ms
    << ",\n  \"replan_p99_ms\": " << s.replan_p99_ms
    << ",\n  \"tasks_completed\": " << s.tasks_completed << ",\n  \"episode\": [";
  for (std::size_t i = 0; i < s.episodes.size(); ++i) {
    const EpisodeMetrics& m = s.episodes[i];
    o << (i ? "," : "") << "\n    {\"seed\": " << m.seed << ", \"collisions\": " << m.collisions
      << ", \"collisions_moving\": " << m.collisions_moving
      << ", \"contact_time_s\": " << m.contact_time_s << ", \"min_separation_m\": ";
    json_number(o, m.min_separation_m);
    o << ", \"time_below_sp_s\": " << m.time_below_sp_s << ", \"stops\": " << m.stops
      << ", \"slowdowns\": " << m.slowdowns << ", \"replan_halts\": " << m.replan_halts
      << ", \"replan_splices\": " << m.replan_splices << ", \"retreats\": " << m.retreats
      << ", \"plans\": " << m.plans << ", \"plan_failures\": " << m.plan_failures
      << ", \"idle_time_s\": " << m.idle_time_s
      << ", \"completion_time_s\": " << m.completion_time_s
      << ", \"tasks_completed\": " << m.tasks_completed
      << ", \"replan_p50_ms\": " << percentile(m.plan_ms, 0.5)
      << ", \"replan_p99_ms\": " << percentile(m.plan_ms, 0.99)
      << ", \"surprise_at_s\": " << m.surprise_at_s << ", \"plan_ms\": [";
    for (std::size_t k = 0; k < m.plan_ms.size(); ++k) o << (k ? ", " : "") << m.plan_ms[k];
    o << "]}";
  }
  o << "\n  ]\n}\n";
  return o.str();
}

void write_png(const std::string& path, const Cell& cell, const EpisodeMetrics& m) {
  const int w = 1400, h = 650;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  // Left: top view, x ∈ [−1, 1] m, y ∈ [−0.3, 1.4] m.
  const double sx = 300, x0 = 330, y0 = 600;
  auto top = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>(x0 + sx * p.x()), static_cast<int>(y0 - sx * (p.y() + 0.3)));
  };
  const Eigen::Vector3d tc = cell.table.pose.translation(), ts = cell.table.size / 2;
  cv::rectangle(img, top(tc - ts), top(tc + ts), cv::Scalar(200, 200, 200), cv::FILLED);
  for (const auto& l : cell.robot_locations)
    cv::circle(img, top(l.pose.translation()), 6, cv::Scalar(0, 120, 0), 2);
  auto path_of = [&](const std::vector<Eigen::Vector3d>& pts, const cv::Scalar& colour) {
    for (std::size_t i = 1; i < pts.size(); ++i)
      cv::line(img, top(pts[i - 1]), top(pts[i]), colour, 1);
  };
  path_of(m.hand_left, cv::Scalar(0, 165, 255));
  path_of(m.hand_right, cv::Scalar(0, 0, 220));
  path_of(m.tcp, cv::Scalar(200, 60, 0));
  cv::putText(img, "top view: TCP (blue), right hand (red), left hand (orange)", {20, 25},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  // Right: separation (green) and S_p (red) over time, 0..1.5 m.
  const int px = 700, pw = 680, py = 60, ph = 540;
  cv::rectangle(img, {px, py}, {px + pw, py + ph}, cv::Scalar(0, 0, 0), 1);
  const double t_end = m.t.empty() ? 1.0 : std::max(1.0, m.t.back());
  auto plot = [&](double t, double v) {
    const double vc = std::clamp(v, 0.0, 1.5);
    return cv::Point(px + static_cast<int>(pw * t / t_end),
                     py + ph - static_cast<int>(ph * vc / 1.5));
  };
  for (std::size_t i = 1; i < m.t.size(); ++i) {
    if (m.separation[i] >= 0 && m.separation[i - 1] >= 0)
      cv::line(img, plot(m.t[i - 1], m.separation[i - 1]), plot(m.t[i], m.separation[i]),
               cv::Scalar(0, 160, 0), 1);
    cv::line(img, plot(m.t[i - 1], m.protective[i - 1]), plot(m.t[i], m.protective[i]),
             cv::Scalar(0, 0, 220), 1);
  }
  std::ostringstream label;
  label << "separation (green) and S_p (red), 0-1.5 m, over " << std::fixed << std::setprecision(1)
        << t_end << " s; min " << std::setprecision(3) << m.min_separation_m << " m, "
        << m.collisions << " collisions";
  cv::putText(img, label.str(), {px, 45}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  if (m.surprise_at_s >= 0)
    cv::line(img, plot(m.surprise_at_s, 0), plot(m.surprise_at_s, 1.5), cv::Scalar(200, 0, 200), 1);
  if (!cv::imwrite(path, img)) throw IoError("cannot write " + path);
}

}  // namespace harc::manipulator_planner::scenario
