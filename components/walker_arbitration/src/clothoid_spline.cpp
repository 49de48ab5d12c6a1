#include "harc/walker_arbitration/clothoid_spline.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <harc/base/check.hpp>
#include <harc/base/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace harc::walker_arbitration {

// ---------------------------------------------------------------------------------------------
// ClothoidSpline

ClothoidSpline::ClothoidSpline(std::vector<Clothoid> segments) : segments_(std::move(segments)) {
  HARC_THROW_UNLESS(!segments_.empty());
  offsets_.reserve(segments_.size() + 1);
  offsets_.push_back(0.0);
  for (std::size_t j = 0; j < segments_.size(); ++j) {
    if (j > 0) {
      const CurveState prev = segments_[j - 1].end();
      const Pose2& next = segments_[j].start();
      const double gap = std::hypot(next.x - prev.x, next.y - prev.y);
      const double turn = std::fabs(next.theta - prev.theta);
      HARC_THROW_UNLESS(gap <= 1e-6 && turn <= 1e-6, j, gap, turn);
    }
    offsets_.push_back(offsets_.back() + segments_[j].length());
  }
}

CurveState ClothoidSpline::at(double s) const {
  HARC_THROW_UNLESS(s >= 0.0 && s <= length(), s, length());
  // The segment whose [offset, next offset) holds s; the last one also takes s = length().
  const auto it = std::upper_bound(offsets_.begin(), offsets_.end() - 1, s);
  const std::size_t j = std::min<std::size_t>(
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - offsets_.begin() - 1, 0)),
      segments_.size() - 1);
  const Clothoid& seg = segments_[j];
  CurveState state = seg.at(std::clamp(s - offsets_[j], 0.0, seg.length()));
  state.s = s;
  return state;
}

std::vector<CurveState> ClothoidSpline::sample(double step) const {
  HARC_THROW_UNLESS(std::isfinite(step) && step > 0.0, step);
  const double total = length();
  const double intervals = std::floor(total / step);
  HARC_THROW_UNLESS(intervals + 2.0 <= static_cast<double>(kMaxSamples), total, step, kMaxSamples);
  std::vector<CurveState> out;
  out.reserve(static_cast<std::size_t>(intervals) + 2);
  for (std::size_t i = 0;; ++i) {
    const double s = static_cast<double>(i) * step;
    if (s >= total - 1e-3 * step) break;
    out.push_back(at(s));
  }
  out.push_back(at(total));
  return out;
}

double ClothoidSpline::max_curvature_jump() const {
  double jump = 0.0;
  for (std::size_t j = 1; j < segments_.size(); ++j) {
    jump = std::max(jump, std::fabs(segments_[j - 1].kappa_end() - segments_[j].kappa()));
  }
  return jump;
}

double ClothoidSpline::jerk() const {
  double sum = 0.0;
  for (const Clothoid& c : segments_) sum += c.length() * c.dkappa() * c.dkappa();
  return sum;
}

// ---------------------------------------------------------------------------------------------
// G2 fit

namespace {

using Vector = Eigen::VectorXd;
using SparseMatrix = Eigen::SparseMatrix<double>;

/// The waypoints and their chord directions, unwrapped along the chain so that a heading can
/// be kept within π of both chords it joins (where each G1 fit is continuous in it).
struct Chain {
  std::vector<Point2> points;
  std::vector<double> chord;  ///< φ'_j of segment j, consecutive values within π
  int n = 0;                  ///< points
  int interior() const { return n - 2; }
};

Chain make_chain(const std::vector<Point2>& points) {
  Chain c;
  c.points = points;
  c.n = static_cast<int>(points.size());
  for (int j = 0; j + 1 < c.n; ++j) {
    const double phi = std::atan2(points[j + 1].y - points[j].y, points[j + 1].x - points[j].x);
    c.chord.push_back(j == 0 ? phi : c.chord.back() + wrap_angle(phi - c.chord.back()));
  }
  return c;
}

/// Headings where every G1 fit is continuous: free headings within π of their chords.
bool admissible(const Chain& c, const std::vector<double>& theta, bool start_free, bool end_free) {
  constexpr double kMargin = M_PI - 1e-9;
  for (int i = 1; i + 1 < c.n; ++i) {
    if (std::fabs(theta[i] - c.chord[i - 1]) >= kMargin) return false;
    if (std::fabs(theta[i] - c.chord[i]) >= kMargin) return false;
  }
  if (start_free && std::fabs(theta[0] - c.chord[0]) >= kMargin) return false;
  if (end_free && std::fabs(theta[c.n - 1] - c.chord[c.n - 2]) >= kMargin) return false;
  return true;
}

/// Fits every segment; false when a fit fails (then `fits` is unusable).
bool fit_segments(const Chain& c, const std::vector<double>& theta, std::vector<G1Fit>& fits) {
  fits.clear();
  try {
    for (int j = 0; j + 1 < c.n; ++j) {
      fits.push_back(fit_g1(Pose2{c.points[j].x, c.points[j].y, theta[j]},
                            Pose2{c.points[j + 1].x, c.points[j + 1].y, theta[j + 1]}));
    }
  } catch (const Error&) {
    return false;
  }
  return true;
}

/// ∂κ_end/∂θ_q of a fit (q = 0 its start heading, 1 its end heading).
double dkappa_end(const G1Fit& f, int q) {
  const G1Sensitivity& d = f.sensitivity;
  return d.kappa[q] + d.dkappa[q] * f.curve.length() + f.curve.dkappa() * d.length[q];
}

/// c_i = κ_end(i−1) − κ_start(i), i = 1 … n−2, as entry i−1.
Vector residual(const std::vector<G1Fit>& fits) {
  Vector r(static_cast<Eigen::Index>(fits.size()) - 1);
  for (std::size_t i = 1; i < fits.size(); ++i) {
    r(static_cast<Eigen::Index>(i) - 1) = fits[i - 1].curve.kappa_end() - fits[i].curve.kappa();
  }
  return r;
}

/// ∂c/∂θ_interior: tridiagonal, row and column i−1 for node i.
SparseMatrix interior_jacobian(const std::vector<G1Fit>& fits, bool transpose) {
  const int m = static_cast<int>(fits.size()) - 1;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(3 * static_cast<std::size_t>(m));
  auto add = [&](int row, int col, double v) {
    if (transpose) std::swap(row, col);
    entries.emplace_back(row, col, v);
  };
  for (int i = 1; i <= m; ++i) {
    const G1Fit& before = fits[i - 1];
    const G1Fit& after = fits[i];
    if (i > 1) add(i - 1, i - 2, dkappa_end(before, 0));
    add(i - 1, i - 1, dkappa_end(before, 1) - after.sensitivity.kappa[0]);
    if (i < m) add(i - 1, i, -after.sensitivity.kappa[1]);
  }
  SparseMatrix j(m, m);
  j.setFromTriplets(entries.begin(), entries.end());
  j.makeCompressed();
  return j;
}

double objective(const std::vector<G1Fit>& fits) {
  double f = 0.0;
  for (const G1Fit& fit : fits) f += fit.curve.length() * fit.curve.dkappa() * fit.curve.dkappa();
  return f;
}

/// ∂F/∂θ_j for every node, F = Σ L κ′².
Vector objective_gradient(const std::vector<G1Fit>& fits) {
  Vector g = Vector::Zero(static_cast<Eigen::Index>(fits.size()) + 1);
  for (std::size_t j = 0; j < fits.size(); ++j) {
    const Clothoid& c = fits[j].curve;
    const G1Sensitivity& d = fits[j].sensitivity;
    for (int q = 0; q < 2; ++q) {
      g(static_cast<Eigen::Index>(j) + q) +=
          d.length[q] * c.dkappa() * c.dkappa() + 2 * c.length() * c.dkappa() * d.dkappa[q];
    }
  }
  return g;
}

double max_abs(const Vector& v) { return v.size() == 0 ? 0.0 : v.cwiseAbs().maxCoeff(); }

/// −H⁻¹g for the (1×1 or 2×2, symmetrised) Hessian of the free ends, its spectrum shifted
/// to positive definite first (Levenberg) so that the step always descends.
Vector newton_step(const Eigen::Matrix2d& hessian, const Vector& g) {
  const double scale = std::max(hessian.cwiseAbs().maxCoeff(), 1e-12);
  const double floor_eig = 1e-8 * scale;
  Vector step(g.size());
  if (g.size() == 1) {
    step(0) = -g(0) / std::max(hessian(0, 0), floor_eig);
    return step;
  }
  const double a = hessian(0, 0);
  const double d = hessian(1, 1);
  const double b = 0.5 * (hessian(0, 1) + hessian(1, 0));
  const double min_eig = 0.5 * (a + d) - std::hypot(0.5 * (a - d), b);
  const double shift = min_eig < floor_eig ? floor_eig - min_eig : 0.0;
  const double a2 = a + shift;
  const double d2 = d + shift;
  const double det = a2 * d2 - b * b;
  step(0) = -(d2 * g(0) - b * g(1)) / det;
  step(1) = -(a2 * g(1) - b * g(0)) / det;
  return step;
}

class G2Solver {
 public:
  G2Solver(Chain chain, const SplineEnds& ends, const G2Options& options)
      : c_(std::move(chain)),
        start_free_(!ends.start_heading),
        end_free_(!ends.end_heading),
        options_(options) {}

  /// One feasible point: headings, their fits, F and, with free ends, the reduced gradient.
  struct Point {
    std::vector<double> theta;
    std::vector<G1Fit> fits;
    double f = 0.0;
    Vector gradient;  ///< over the free ends, in order (start, end)
  };

  /// Solves c(θ) = 0 for the interior headings of `p.theta` (the ends stay), from there.
  bool solve_interior(Point& p) {
    if (!fit_segments(c_, p.theta, p.fits)) return false;
    Vector r = residual(p.fits);
    for (int it = 0; it < options_.max_newton_iterations; ++it) {
      note(p.theta, max_abs(r));
      if (max_abs(r) <= options_.curvature_tolerance) return true;
      Eigen::SparseLU<SparseMatrix> lu;
      lu.compute(interior_jacobian(p.fits, false));
      if (lu.info() != Eigen::Success) return false;
      const Vector d = lu.solve(r);
      if (!d.allFinite()) return false;
      ++iterations_;
      // Damped Newton: at most 0.5 rad per heading, halved until ‖c‖ falls.
      double alpha = std::min(1.0, 0.5 / std::max(max_abs(d), 1e-300));
      std::vector<double> trial = p.theta;
      std::vector<G1Fit> trial_fits;
      bool accepted = false;
      for (; alpha >= 1e-6; alpha /= 2) {
        for (int i = 1; i + 1 < c_.n; ++i) trial[i] = p.theta[i] - alpha * d(i - 1);
        if (!admissible(c_, trial, start_free_, end_free_)) continue;
        if (!fit_segments(c_, trial, trial_fits)) continue;
        const Vector tr = residual(trial_fits);
        if (tr.norm() <= (1.0 - alpha / 4) * r.norm()) {
          accepted = true;
          r = tr;
          break;
        }
      }
      if (!accepted) return false;
      p.theta = std::move(trial);
      p.fits = std::move(trial_fits);
    }
    note(p.theta, max_abs(r));
    return max_abs(r) <= options_.curvature_tolerance;
  }

  /// solve_interior, then F and its reduced gradient over the free ends.
  bool evaluate(Point& p) {
    if (!admissible(c_, p.theta, start_free_, end_free_)) return false;
    if (!solve_interior(p)) return false;
    p.f = objective(p.fits);
    const Vector g = objective_gradient(p.fits);
    Eigen::SparseLU<SparseMatrix> lu;
    lu.compute(interior_jacobian(p.fits, true));
    if (lu.info() != Eigen::Success) return false;
    const Vector lambda = lu.solve(g.segment(1, c_.interior()));
    if (!lambda.allFinite()) return false;
    p.gradient.resize(free_count());
    Eigen::Index k = 0;
    // Only the first node's and the last node's curvature constraint depends on an end.
    if (start_free_) p.gradient(k++) = g(0) - dkappa_end(p.fits.front(), 0) * lambda(0);
    if (end_free_) {
      p.gradient(k++) =
          g(c_.n - 1) + p.fits.back().sensitivity.kappa[1] * lambda(c_.interior() - 1);
    }
    return true;
  }

  int free_count() const { return (start_free_ ? 1 : 0) + (end_free_ ? 1 : 0); }
  int free_index(int k) const { return (k == 0 && start_free_) ? 0 : c_.n - 1; }

  /// The box a free end heading stays in: within kFreeEndBound of its end chord.
  double lower(int col) const { return end_chord(col) - kFreeEndBound; }
  double upper(int col) const { return end_chord(col) + kFreeEndBound; }
  double end_chord(int col) const {
    return free_index(col) == 0 ? c_.chord[0] : c_.chord[c_.n - 2];
  }

  /// Projected Newton with backtracking on the free ends inside their box; every accepted
  /// point is G2. An end at its bound with the gradient pushing outwards stays there.
  void minimise(Point& p) {
    const int k = free_count();
    constexpr double kH = 1e-6;
    for (int it = 0; it < options_.max_optimisation_iterations; ++it) {
      // Hessian from central differences of the reduced gradient.
      Eigen::Matrix2d h = Eigen::Matrix2d::Zero();
      bool have_hessian = true;
      for (int col = 0; col < k && have_hessian; ++col) {
        Point plus = p;
        Point minus = p;
        plus.theta[free_index(col)] += kH;
        minus.theta[free_index(col)] -= kH;
        have_hessian = evaluate(plus) && evaluate(minus);
        if (have_hessian) {
          for (int row = 0; row < k; ++row) {
            h(row, col) = (plus.gradient(row) - minus.gradient(row)) / (2 * kH);
          }
        }
      }
      // The ends that may move: not held at a bound by the gradient.
      int moving[2];
      int m = 0;
      for (int col = 0; col < k; ++col) {
        const double th = p.theta[free_index(col)];
        const bool held = (th <= lower(col) + 1e-12 && p.gradient(col) > 0) ||
                          (th >= upper(col) - 1e-12 && p.gradient(col) < 0);
        if (!held) moving[m++] = col;
      }
      if (m == 0) return;
      Eigen::Matrix2d hm = Eigen::Matrix2d::Zero();
      Vector gm(m);
      for (int a = 0; a < m; ++a) {
        gm(a) = p.gradient(moving[a]);
        for (int b = 0; b < m; ++b) hm(a, b) = h(moving[a], moving[b]);
      }
      Vector step_m =
          have_hessian ? newton_step(hm, gm) : Vector(-gm / std::max(max_abs(gm), 1e-300) * 0.1);
      if (!step_m.allFinite()) return;
      const double longest = max_abs(step_m);
      if (longest > 0.5) step_m *= 0.5 / longest;
      bool accepted = false;
      for (double alpha = 1.0; alpha >= 1e-8; alpha /= 2) {
        Point trial = p;
        double slope = 0.0;
        double moved = 0.0;
        for (int a = 0; a < m; ++a) {
          const int col = moving[a];
          double& th = trial.theta[free_index(col)];
          const double before = th;
          th = std::clamp(th + alpha * step_m(a), lower(col), upper(col));
          slope += p.gradient(col) * (th - before);
          moved = std::max(moved, std::fabs(th - before));
        }
        if (slope >= 0.0) return;  // no descent left: stationary up to rounding
        if (!evaluate(trial)) continue;
        if (trial.f <= p.f + 1e-4 * slope) {
          const bool done = moved < 1e-10 || p.f - trial.f <= 1e-15 * p.f;
          p = std::move(trial);
          accepted = true;
          if (done) return;
          break;
        }
      }
      if (!accepted) return;
    }
  }

  /// Keeps the headings with the smallest curvature jump seen, for a G1 answer on failure.
  void note(const std::vector<double>& theta, double jump) {
    if (jump < best_jump_) {
      best_jump_ = jump;
      best_theta_ = theta;
    }
  }

  const std::vector<double>& best_theta() const { return best_theta_; }
  int iterations() const { return iterations_; }
  const Chain& chain() const { return c_; }
  bool start_free() const { return start_free_; }
  bool end_free() const { return end_free_; }

 private:
  Chain c_;
  bool start_free_;
  bool end_free_;
  G2Options options_;
  int iterations_ = 0;
  double best_jump_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_theta_;
};

/// The tangent at B of the circle through A, B, C: θ_B = φ_AB + φ_BC − φ_AC, unwrapped
/// relative to the incoming chord φ_AB.
double circle_tangent(const Point2& a, const Point2& b, const Point2& c, double chord_ab) {
  const double phi_bc = std::atan2(c.y - b.y, c.x - b.x);
  const double phi_ac = std::atan2(c.y - a.y, c.x - a.x);
  return chord_ab + wrap_angle(phi_bc - chord_ab) - wrap_angle(phi_ac - chord_ab);
}

std::vector<double> initial_headings(const Chain& c, const SplineEnds& ends) {
  std::vector<double> theta(static_cast<std::size_t>(c.n));
  for (int i = 1; i + 1 < c.n; ++i) {
    theta[i] = circle_tangent(c.points[i - 1], c.points[i], c.points[i + 1], c.chord[i - 1]);
  }
  // A free end takes its end circle's tangent: a chord's direction is the mean of the tangents
  // at its ends on a circle arc. Two points: a straight line.
  const int last = c.n - 1;
  theta[0] =
      ends.start_heading ? *ends.start_heading : (c.n > 2 ? 2 * c.chord[0] - theta[1] : c.chord[0]);
  theta[last] = ends.end_heading
                    ? *ends.end_heading
                    : (c.n > 2 ? 2 * c.chord[last - 1] - theta[last - 1] : c.chord[last - 1]);
  if (!ends.start_heading) {
    theta[0] = std::clamp(theta[0], c.chord[0] - kFreeEndBound, c.chord[0] + kFreeEndBound);
  }
  if (!ends.end_heading) {
    theta[last] = std::clamp(theta[last], c.chord[last - 1] - kFreeEndBound,
                             c.chord[last - 1] + kFreeEndBound);
  }
  if (c.n == 2) {
    // One segment: a free end mirrors the given one about the chord (a circle arc, κ′ = 0).
    if (ends.start_heading && !ends.end_heading) theta[1] = 2 * c.chord[0] - theta[0];
    if (!ends.start_heading && ends.end_heading) theta[0] = 2 * c.chord[0] - theta[1];
  }
  return theta;
}

/// The chain of fitted segments with the heading made continuous across nodes (each segment's
/// start heading moved by whole turns to where the previous one ends).
ClothoidSpline chain_of(const std::vector<G1Fit>& fits) {
  std::vector<Clothoid> segments;
  segments.reserve(fits.size());
  for (const G1Fit& f : fits) {
    Pose2 start = f.curve.start();
    if (!segments.empty()) {
      const double arrive = segments.back().theta_end();
      start.theta += 2 * M_PI * std::round((arrive - start.theta) / (2 * M_PI));
    }
    segments.emplace_back(start, f.curve.kappa(), f.curve.dkappa(), f.curve.length());
  }
  return ClothoidSpline(std::move(segments));
}

}  // namespace

G2Fit fit_g2_spline(const std::vector<Point2>& points, const SplineEnds& ends,
                    const G2Options& options) {
  HARC_THROW_UNLESS(points.size() >= 2 && points.size() <= kMaxSplinePoints, points.size(),
                    kMaxSplinePoints);
  for (std::size_t i = 0; i < points.size(); ++i) {
    HARC_THROW_UNLESS(std::isfinite(points[i].x) && std::isfinite(points[i].y), i, points[i].x,
                      points[i].y);
    if (i > 0) {
      const double chord = std::hypot(points[i].x - points[i - 1].x, points[i].y - points[i - 1].y);
      HARC_THROW_UNLESS(chord >= kMinChord, i, chord, kMinChord);
    }
  }
  HARC_THROW_UNLESS(!ends.start_heading || std::isfinite(*ends.start_heading), *ends.start_heading);
  HARC_THROW_UNLESS(!ends.end_heading || std::isfinite(*ends.end_heading), *ends.end_heading);
  HARC_THROW_UNLESS(options.curvature_tolerance > 0.0 && options.max_newton_iterations > 0 &&
                        options.max_optimisation_iterations >= 0,
                    options.curvature_tolerance, options.max_newton_iterations,
                    options.max_optimisation_iterations);

  Chain chain = make_chain(points);
  std::vector<double> theta = initial_headings(chain, ends);
  if (chain.n == 2) {
    std::vector<G1Fit> fits;
    fits.push_back(fit_g1(Pose2{points[0].x, points[0].y, theta[0]},
                          Pose2{points[1].x, points[1].y, theta[1]}));
    return G2Fit{chain_of(fits), true, 0.0, 0};
  }

  G2Solver solver(std::move(chain), ends, options);
  G2Solver::Point p;
  p.theta = theta;
  const bool g2 = solver.evaluate(p);
  if (g2 && solver.free_count() > 0) solver.minimise(p);
  if (!g2) {
    // The best headings seen (or the initial guess) as a G1 spline.
    std::vector<G1Fit> fits;
    if (solver.best_theta().empty() || !fit_segments(solver.chain(), solver.best_theta(), fits)) {
      fits.clear();  // the initial guess, fitted again to report why if even that fails
      for (int j = 0; j + 1 < solver.chain().n; ++j) {
        fits.push_back(fit_g1(Pose2{points[j].x, points[j].y, theta[j]},
                              Pose2{points[j + 1].x, points[j + 1].y, theta[j + 1]}));
      }
    }
    ClothoidSpline spline = chain_of(fits);
    const double jump = spline.max_curvature_jump();
    return G2Fit{std::move(spline), false, jump, solver.iterations()};
  }
  ClothoidSpline spline = chain_of(p.fits);
  const double jump = spline.max_curvature_jump();
  return G2Fit{std::move(spline), jump <= options.curvature_tolerance, jump, solver.iterations()};
}

}  // namespace harc::walker_arbitration
