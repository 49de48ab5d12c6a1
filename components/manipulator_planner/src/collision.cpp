#include "harc/manipulator_planner/collision.hpp"

#include <harc/base/check.hpp>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <limits>

namespace harc::manipulator_planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// FCL's capsule is centred on its frame's origin along z; a degenerate segment is a sphere.
std::unique_ptr<fcl::CollisionObjectd> capsule_object(const Capsule& c) {
  const Eigen::Vector3d axis = c.b - c.a;
  const double length = axis.norm();
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = (c.a + c.b) / 2;
  std::shared_ptr<fcl::CollisionGeometryd> shape;
  if (length < 1e-12) {
    shape = std::make_shared<fcl::Sphered>(c.radius);
  } else {
    tf.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis / length)
                      .toRotationMatrix();
    shape = std::make_shared<fcl::Capsuled>(c.radius, length);
  }
  return std::make_unique<fcl::CollisionObjectd>(shape, tf);
}

double pair_distance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::DistanceRequestd request;
  // FCL's own GJK: about as accurate as libccd's here and several times faster on
  // capsule-box pairs (the roadmap's static checks spent most of their time in libccd).
  request.gjk_solver_type = fcl::GST_INDEP;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  // FCL reports overlap as a negative (or −1) distance.
  return std::max(0.0, result.min_distance);
}

bool pair_collides(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(&a, &b, request, result) > 0;
}

bool finite(const std::vector<Capsule>& cs) {
  for (const Capsule& c : cs)
    if (!c.a.allFinite() || !c.b.allFinite() || !std::isfinite(c.radius) || c.radius < 0)
      return false;
  return true;
}

}  // namespace

struct CollisionChecker::Impl {
  ArmModel arm;
  std::vector<std::string> static_names;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> static_objects;

  explicit Impl(const Cell& cell) : arm(cell.arm) {
    auto add_box = [&](const std::string& name, const Box& b) {
      static_names.push_back(name);
      static_objects.push_back(std::make_unique<fcl::CollisionObjectd>(
          std::make_shared<fcl::Boxd>(b.size), fcl::Transform3d(b.pose.matrix())));
    };
    add_box("table", cell.table);
    for (const Obstacle& o : cell.obstacles) {
      if (const Box* b = std::get_if<Box>(&o.shape)) {
        add_box(o.name, *b);
      } else {
        const Cylinder& c = std::get<Cylinder>(o.shape);
        static_names.push_back(o.name);
        static_objects.push_back(std::make_unique<fcl::CollisionObjectd>(
            std::make_shared<fcl::Cylinderd>(c.radius, c.length),
            fcl::Transform3d(c.pose.matrix())));
      }
    }
  }

  std::vector<std::unique_ptr<fcl::CollisionObjectd>> robot(const Joints& q) const {
    return robot(arm.world_capsules(q));
  }
  static std::vector<std::unique_ptr<fcl::CollisionObjectd>> robot(
      const std::vector<Capsule>& world) {
    std::vector<std::unique_ptr<fcl::CollisionObjectd>> out;
    for (const Capsule& c : world) out.push_back(capsule_object(c));
    return out;
  }

  /// The arm against itself (non-adjacent capsules, ArmModel::self_collision_pairs).
  Separation to_self(const std::vector<Capsule>& world) const {
    std::pair<std::size_t, std::size_t> pair{0, 0};
    const double d = arm.self_distance(world, &pair);
    if (!std::isfinite(d)) return {kInf, "", ""};
    return {d, arm.capsules()[pair.first].name, "self:" + arm.capsules()[pair.second].name};
  }

  bool is_base(std::size_t i) const { return arm.capsules()[i].name == "base"; }

  Separation to_static(const std::vector<std::unique_ptr<fcl::CollisionObjectd>>& robot) const {
    Separation best{kInf, "", ""};
    for (std::size_t i = 0; i < robot.size(); ++i) {
      if (is_base(i)) continue;
      for (std::size_t k = 0; k < static_objects.size(); ++k) {
        const double d = pair_distance(*robot[i], *static_objects[k]);
        if (d < best.distance) best = {d, arm.capsules()[i].name, static_names[k]};
      }
    }
    return best;
  }

  Separation to_human(const std::vector<std::unique_ptr<fcl::CollisionObjectd>>& robot,
                      const std::vector<Capsule>& human) const {
    Separation best{kInf, "", ""};
    for (std::size_t k = 0; k < human.size(); ++k) {
      const auto h = capsule_object(human[k]);
      for (std::size_t i = 0; i < robot.size(); ++i) {
        const double d = pair_distance(*robot[i], *h);
        if (d < best.distance)
          best = {d, arm.capsules()[i].name, "human[" + std::to_string(k) + "]"};
      }
    }
    return best;
  }
};

CollisionChecker::CollisionChecker(const Cell& cell) : impl_(std::make_unique<Impl>(cell)) {}
CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

Separation CollisionChecker::distance_to_static(const Joints& q) const {
  const std::vector<Capsule> world = impl_->arm.world_capsules(q);
  Separation s = impl_->to_static(Impl::robot(world));
  Separation self = impl_->to_self(world);
  return self.distance < s.distance ? self : s;
}

Separation CollisionChecker::distance_to_scene(const Joints& q) const {
  return impl_->to_static(impl_->robot(q));
}

Separation CollisionChecker::distance_to_human(const Joints& q,
                                               const std::vector<Capsule>& human) const {
  HARC_THROW_UNLESS(finite(human), "human capsules must be finite with radius >= 0");
  return impl_->to_human(impl_->robot(q), human);
}

Separation CollisionChecker::distance(const Joints& q, const std::vector<Capsule>& human) const {
  HARC_THROW_UNLESS(finite(human), "human capsules must be finite with radius >= 0");
  const std::vector<Capsule> world = impl_->arm.world_capsules(q);
  const auto robot = Impl::robot(world);
  Separation s = impl_->to_static(robot);
  const Separation self = impl_->to_self(world);
  if (self.distance < s.distance) s = self;
  Separation h = impl_->to_human(robot, human);
  return h.distance < s.distance ? h : s;
}

bool CollisionChecker::in_collision(const Joints& q, const std::vector<Capsule>& human) const {
  HARC_THROW_UNLESS(finite(human), "human capsules must be finite with radius >= 0");
  const std::vector<Capsule> world = impl_->arm.world_capsules(q);
  if (impl_->arm.self_distance(world) <= 0.0) return true;
  const auto robot = Impl::robot(world);
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> person;
  person.reserve(human.size());
  for (const Capsule& c : human) person.push_back(capsule_object(c));
  for (std::size_t i = 0; i < robot.size(); ++i) {
    if (!impl_->is_base(i))
      for (const auto& s : impl_->static_objects)
        if (pair_collides(*robot[i], *s)) return true;
    for (const auto& h : person)
      if (pair_collides(*robot[i], *h)) return true;
  }
  return false;
}

}  // namespace harc::manipulator_planner
