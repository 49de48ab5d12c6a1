#include "harc/walker_arbitration/clothoid.hpp"

#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <cmath>

#include "harc/walker_arbitration/fresnel.hpp"

namespace harc::walker_arbitration {
namespace {

// The paper's guess function for A(φ0, φ1) (a least-squares refinement of 3(φ0 + φ1)).
double initial_a(double phi0, double phi1) {
  constexpr double c[] = {2.989696028701907,  0.716228953608281, -0.458969738821509,
                          -0.502821153340377, 0.261062141752652, -0.045854475238709};
  const double x = phi0 / M_PI;
  const double y = phi1 / M_PI;
  const double xy = x * y;
  const double x2 = x * x;
  const double y2 = y * y;
  return (phi0 + phi1) * (c[0] + xy * (c[1] + xy * c[2]) + (c[3] + xy * c[4]) * (x2 + y2) +
                          c[5] * (x2 * x2 + y2 * y2));
}

constexpr int kMaxNewton = 20;
// |g| is an offset from the chord per metre of chord: 1e-11 keeps a 100 m chord within 1 nm.
constexpr double kNewtonResidual = 1e-11;

}  // namespace

Clothoid::Clothoid(Pose2 start, double kappa, double dkappa, double length)
    : start_(start), kappa_(kappa), dkappa_(dkappa), length_(length) {
  HARC_THROW_UNLESS(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.theta),
                    start.x, start.y, start.theta);
  HARC_THROW_UNLESS(std::isfinite(kappa) && std::isfinite(dkappa), kappa, dkappa);
  HARC_THROW_UNLESS(std::isfinite(length) && length >= 0.0, length);
}

CurveState Clothoid::at(double s) const {
  HARC_THROW_UNLESS(s >= 0.0 && s <= length_, s, length_);
  const FresnelMoments m = generalized_fresnel(dkappa_ * s * s, kappa_ * s, start_.theta);
  CurveState state;
  state.s = s;
  state.x = start_.x + s * m.x[0];
  state.y = start_.y + s * m.y[0];
  state.theta = start_.theta + (kappa_ + 0.5 * dkappa_ * s) * s;
  state.kappa = kappa_ + dkappa_ * s;
  return state;
}

std::vector<CurveState> Clothoid::sample(double step) const {
  HARC_THROW_UNLESS(std::isfinite(step) && step > 0.0, step);
  const double intervals = std::floor(length_ / step);
  HARC_THROW_UNLESS(intervals + 2.0 <= static_cast<double>(kMaxSamples), length_, step,
                    kMaxSamples);
  std::vector<CurveState> out;
  out.reserve(static_cast<std::size_t>(intervals) + 2);
  for (std::size_t i = 0;; ++i) {
    const double s = static_cast<double>(i) * step;
    // The last sample is length() itself; one closer than a thousandth of a step is dropped.
    if (s >= length_ - 1e-3 * step) break;
    out.push_back(at(s));
  }
  out.push_back(end());
  return out;
}

G1Fit fit_g1(const Pose2& start, const Pose2& end) {
  HARC_THROW_UNLESS(std::isfinite(start.x) && std::isfinite(start.y) && std::isfinite(start.theta),
                    start.x, start.y, start.theta);
  HARC_THROW_UNLESS(std::isfinite(end.x) && std::isfinite(end.y) && std::isfinite(end.theta), end.x,
                    end.y, end.theta);
  const double dx = end.x - start.x;
  const double dy = end.y - start.y;
  const double r = std::hypot(dx, dy);
  HARC_THROW_UNLESS(r >= kMinChord, r, kMinChord);
  const double phi = std::atan2(dy, dx);
  const double phi0 = wrap_angle(start.theta - phi);
  const double phi1 = wrap_angle(end.theta - phi);
  const double delta = phi1 - phi0;

  double a = initial_a(phi0, phi1);
  FresnelMoments m = generalized_fresnel(2 * a, delta - a, phi0);
  int iterations = 0;
  // Converged when g is at rounding level or the step stops moving A.
  while (iterations < kMaxNewton && std::fabs(m.y[0]) > 1e-15) {
    const double step = m.y[0] / (m.x[2] - m.x[1]);
    a -= step;
    ++iterations;
    m = generalized_fresnel(2 * a, delta - a, phi0);
    if (std::fabs(step) <= 1e-14 * (1.0 + std::fabs(a))) break;
  }
  if (!(std::fabs(m.y[0]) <= kNewtonResidual && m.x[0] > 0.0)) {
    throw Error(str("G1 clothoid fit did not converge from (", start.x, ", ", start.y, ", ",
                    start.theta, ") to (", end.x, ", ", end.y, ", ", end.theta,
                    "): g(A) = ", m.y[0], " after ", iterations, " Newton iterations"));
  }
  const double length = r / m.x[0];
  const double kappa = (delta - a) / length;
  const double dkappa = 2 * a / (length * length);

  // Implicit differentiation of g(A; φ0, φ1) = ∫₀¹ sin ψ = 0 with ψ = A(t² − t) + φ1 t + φ0(1 − t):
  // g_A = X2 − X1, g_φ0 = X0 − X1, g_φ1 = X1; and of h = X_0 = ∫₀¹ cos ψ, L = r/h:
  // h_A = −(Y2 − Y1), h_φ0 = −(Y0 − Y1), h_φ1 = −Y1. Moving θ0 (θ1) at fixed points moves φ0 (φ1).
  const double g_a = m.x[2] - m.x[1];
  const double g_phi[2] = {m.x[0] - m.x[1], m.x[1]};
  const double h_a = -(m.y[2] - m.y[1]);
  const double h_phi[2] = {-(m.y[0] - m.y[1]), -m.y[1]};
  const double d_delta[2] = {-1.0, 1.0};
  G1Sensitivity sens;
  for (int i = 0; i < 2; ++i) {
    const double da = -g_phi[i] / g_a;
    const double dh = h_phi[i] + h_a * da;
    sens.length[i] = -length * dh / m.x[0];
    sens.kappa[i] = (d_delta[i] - da) / length - kappa * sens.length[i] / length;
    sens.dkappa[i] = 2 * da / (length * length) - 2 * dkappa * sens.length[i] / length;
  }
  return G1Fit{Clothoid(start, kappa, dkappa, length), sens, iterations};
}

}  // namespace harc::walker_arbitration
