#include "harc/manipulator_planner/roadmap.hpp"

#include "harc/manipulator_planner/motion_bound.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <variant>

namespace harc::manipulator_planner {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Joints to_joints(const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  Joints q{};
  std::copy(v, v + 6, q.begin());
  return q;
}

/// Uniform in the bounds from a seeded generator, with the named configurations first.
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed, std::vector<Joints> first)
      : ob::StateSampler(space), engine_(seed), first_(std::move(first)) {
    bounds_ = space->as<ob::RealVectorStateSpace>()->getBounds();
  }
  void sampleUniform(ob::State* state) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    if (next_ < first_.size()) {
      std::copy(first_[next_].begin(), first_[next_].end(), v);
      ++next_;
      return;
    }
    for (std::size_t j = 0; j < 6; ++j)
      v[j] = std::uniform_real_distribution<double>(bounds_.low[j], bounds_.high[j])(engine_);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* c = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t j = 0; j < 6; ++j)
      v[j] = std::clamp(
          std::uniform_real_distribution<double>(c[j] - distance, c[j] + distance)(engine_),
          bounds_.low[j], bounds_.high[j]);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double* c = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (std::size_t j = 0; j < 6; ++j)
      v[j] = std::clamp(std::normal_distribution<double>(c[j], std_dev)(engine_), bounds_.low[j],
                        bounds_.high[j]);
  }

 private:
  std::mt19937_64 engine_;
  std::vector<Joints> first_;
  std::size_t next_ = 0;
  ob::RealVectorBounds bounds_{6};
};

class ClearanceMotionValidator : public ob::MotionValidator {
 public:
  ClearanceMotionValidator(const ob::SpaceInformationPtr& si, const StaticClearance& clearance,
                           double margin, double min_progress)
      : ob::MotionValidator(si),
        clearance_(clearance),
        margin_(margin),
        min_progress_(min_progress) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = clearance_.motion_valid(to_joints(s1), to_joints(s2), margin_, min_progress_);
    if (ok) ++valid_;
    else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    // PRM does not ask for the last valid state; report the start as the safe end.
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
      last_valid.second = 0.0;
    }
    return ok;
  }

 private:
  const StaticClearance& clearance_;
  double margin_, min_progress_;
};

std::size_t component_count_of(const std::vector<std::uint32_t>& targets, const Roadmap& roadmap) {
  // Union-find over the edges; returns how many distinct components the targets fall in.
  std::vector<std::uint32_t> parent(roadmap.nodes.size());
  std::iota(parent.begin(), parent.end(), 0U);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& [a, b] : roadmap.edges) parent[find(a)] = find(b);
  std::vector<std::uint32_t> roots;
  for (std::uint32_t t : targets) roots.push_back(find(t));
  std::sort(roots.begin(), roots.end());
  return static_cast<std::size_t>(std::unique(roots.begin(), roots.end()) - roots.begin());
}

}  // namespace

void validate(const RoadmapOptions& o) {
  HARC_THROW_UNLESS(o.nodes >= 2 && o.nodes <= 100000, o.nodes);
  HARC_THROW_UNLESS(o.neighbours >= 1 && o.neighbours <= 100, o.neighbours);
  HARC_THROW_UNLESS(std::isfinite(o.sampling_margin_rad) && o.sampling_margin_rad >= 0,
                    o.sampling_margin_rad);
  HARC_THROW_UNLESS(std::isfinite(o.static_margin_m) && o.static_margin_m >= 0, o.static_margin_m);
  HARC_THROW_UNLESS(std::isfinite(o.min_progress_m) && o.min_progress_m > 0, o.min_progress_m);
}

std::uint32_t Roadmap::node(const std::string& name) const {
  for (const auto& [n, i] : named)
    if (n == name) return i;
  throw InvalidArgument(str("roadmap has no configuration named '", name, "'"));
}

std::vector<std::vector<std::uint32_t>> Roadmap::adjacency() const {
  std::vector<std::vector<std::uint32_t>> adj(nodes.size());
  for (const auto& [a, b] : edges) {
    adj[a].push_back(b);
    adj[b].push_back(a);
  }
  return adj;
}

StaticClearance::StaticClearance(const Cell& cell)
    : arm_(cell.arm), checker_(cell), lever_(lever_arms(cell.arm)) {
  static_boxes_.push_back(bounding_box(cell.table));
  for (const Obstacle& o : cell.obstacles)
    static_boxes_.push_back(
        std::visit([](const auto& shape) { return bounding_box(shape); }, o.shape));
  for (const LinkCapsule& c : arm_.capsules()) is_base_.push_back(c.name == "base");
}

StaticClearance::Bounds StaticClearance::bounds(const Joints& q, double exact_below) const {
  const std::vector<Capsule> arm = arm_.world_capsules(q);
  double bound = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < arm.size(); ++i) {
    if (is_base_[i]) continue;  // bolted to the mount, as in CollisionChecker
    const Eigen::AlignedBox3d box = bounding_box(arm[i]);
    for (const Eigen::AlignedBox3d& s : static_boxes_) bound = std::min(bound, box_gap(box, s));
  }
  Bounds out;
  out.self = arm_.self_distance(arm);
  out.scene = bound > exact_below ? bound : checker_.distance_to_scene(q).distance;
  return out;
}

double StaticClearance::lower_bound(const Joints& q, double exact_below) const {
  const Bounds b = bounds(q, exact_below);
  return std::min(b.scene, b.self);
}

bool StaticClearance::valid(const Joints& q, double margin) const {
  for (double v : q)
    if (!std::isfinite(v)) return false;
  return arm_.limits().contains(q) && lower_bound(q, margin) >= margin;
}

bool StaticClearance::motion_valid(const Joints& a, const Joints& b, double margin,
                                   double min_progress_m) const {
  const double length = displacement_bound(lever_, a, b);  // weighted length of the edge
  // Box gaps are loose; below this FCL's exact distance gives longer steps.
  const double exact_below = margin + 0.15;
  double s = 0.0;
  while (true) {
    Joints q{};
    for (std::size_t j = 0; j < 6; ++j) q[j] = s >= 1.0 ? b[j] : a[j] + s * (b[j] - a[j]);
    const Bounds d = bounds(q, exact_below);
    if (std::min(d.scene, d.self) < margin + min_progress_m) return false;
    if (length <= 0.0 || s >= 1.0) return true;
    // The scene is still: a capsule closes on it at most by the displacement bound. Two arm
    // capsules may both move, towards each other: their gap closes at most twice as fast.
    const double budget = std::min(d.scene - margin, (d.self - margin) / 2);
    s = std::min(1.0, s + budget / length);
  }
}

Roadmap build_roadmap(const Cell& cell, const RoadmapOptions& options) {
  validate(options);
  const StaticClearance clearance(cell);
  const JointLimits& limits = cell.arm.limits();

  // Named configurations, each once.
  std::vector<std::pair<std::string, Joints>> named{{"home", cell.home}};
  for (const Location& l : cell.robot_locations) named.emplace_back(l.name, l.joints);
  std::vector<Joints> distinct;
  for (const auto& [name, q] : named) {
    if (!clearance.valid(q, options.static_margin_m))
      throw ConfigError(str(cell.source, ": robot configuration '", name, "' is within ",
                            options.static_margin_m,
                            " m of the table or an obstacle (or outside the limits)"));
    if (std::find(distinct.begin(), distinct.end(), q) == distinct.end()) distinct.push_back(q);
  }

  // OMPL would print through its global console handler; a core never prints.
  ompl::msg::noOutputHandler();
  auto space = std::make_shared<ob::RealVectorStateSpace>(6);
  ob::RealVectorBounds bounds(6);
  for (std::size_t j = 0; j < 6; ++j) {
    double lo = distinct[0][j], hi = distinct[0][j];
    for (const Joints& q : distinct) {
      lo = std::min(lo, q[j]);
      hi = std::max(hi, q[j]);
    }
    bounds.low[j] = std::max(limits.min_position[j], lo - options.sampling_margin_rad);
    bounds.high[j] = std::min(limits.max_position[j], hi + options.sampling_margin_rad);
    if (bounds.high[j] <= bounds.low[j]) bounds.high[j] = bounds.low[j] + 1e-9;
  }
  space->setBounds(bounds);
  space->setStateSamplerAllocator([&](const ob::StateSpace* s) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSampler>(s, options.seed, distinct);
  });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(
      [&](const ob::State* s) { return clearance.valid(to_joints(s), options.static_margin_m); });
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(
      si, clearance, options.static_margin_m, options.min_progress_m));
  si->setup();

  og::PRM prm(si, options.prm_star);
  prm.setNearestNeighbors<ompl::NearestNeighborsLinear>();
  // PRM gives its own structure a distance function only when it creates it.
  prm.getNearestNeighbors()->setDistanceFunction(
      [&prm, si](const og::PRM::Vertex a, const og::PRM::Vertex b) {
        const auto state_of = boost::get(og::PRM::vertex_state_t(), prm.getRoadmap());
        return si->distance(state_of[a], state_of[b]);
      });
  if (!options.prm_star) prm.setMaxNearestNeighbors(options.neighbours);
  prm.setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
  prm.setup();

  auto export_graph = [&]() {
    Roadmap r;
    const auto& g = prm.getRoadmap();
    const auto state_of = boost::get(og::PRM::vertex_state_t(), g);
    for (auto [v, end] = boost::vertices(g); v != end; ++v)
      r.nodes.push_back(to_joints(state_of[*v]));
    for (auto [e, end] = boost::edges(g); e != end; ++e) {
      auto a = static_cast<std::uint32_t>(boost::source(*e, g));
      auto b = static_cast<std::uint32_t>(boost::target(*e, g));
      if (a > b) std::swap(a, b);
      r.edges.emplace_back(a, b);
    }
    std::sort(r.edges.begin(), r.edges.end());
    for (const auto& [name, q] : named) {
      const auto it = std::find(r.nodes.begin(), r.nodes.end(), q);
      HARC_ASSERT(it != r.nodes.end());
      r.named.emplace_back(name, static_cast<std::uint32_t>(it - r.nodes.begin()));
    }
    return r;
  };

  std::size_t target = std::max(options.nodes, distinct.size());
  while (true) {
    prm.growRoadmap(
        ob::PlannerTerminationCondition([&] { return prm.milestoneCount() >= target; }));
    Roadmap r = export_graph();
    std::vector<std::uint32_t> ids;
    for (const auto& nq : r.named) ids.push_back(nq.second);
    if (component_count_of(ids, r) == 1) return r;
    if (target >= 4 * options.nodes)
      throw ConfigError(str(cell.source, ": the roadmap of ", target,
                            " nodes does not connect home and every robot location "
                            "(more nodes or a larger sampling_margin_rad may)"));
    target += options.nodes / 2;
  }
}

}  // namespace harc::manipulator_planner
