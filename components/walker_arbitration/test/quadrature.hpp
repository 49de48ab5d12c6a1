#pragma once
// Composite Gauss–Legendre quadrature: the independent reference the Fresnel and clothoid
// tests compare against (nothing here shares code with the library).

#include <cmath>
#include <vector>

namespace harc::walker_arbitration::test {

class GaussLegendre {
 public:
  /// The n-point rule on [−1, 1], nodes by Newton on the Legendre recurrence.
  explicit GaussLegendre(int n) {
    for (int i = 1; i <= n; ++i) {
      double z = std::cos(M_PI * (i - 0.25) / (n + 0.5));
      double dp = 0.0;
      for (int it = 0; it < 100; ++it) {
        double p1 = 1.0;
        double p2 = 0.0;
        for (int j = 1; j <= n; ++j) {
          const double p3 = p2;
          p2 = p1;
          p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
        }
        dp = n * (z * p1 - p2) / (z * z - 1.0);
        const double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-16) break;
      }
      nodes_.push_back(z);
      weights_.push_back(2.0 / ((1.0 - z * z) * dp * dp));
    }
  }

  /// ∫_lo^hi f over `panels` equal panels.
  template <class F>
  double integrate(F f, double lo, double hi, int panels) const {
    const double width = (hi - lo) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
      const double mid = lo + (p + 0.5) * width;
      double part = 0.0;
      for (std::size_t i = 0; i < nodes_.size(); ++i) {
        part += weights_[i] * f(mid + 0.5 * width * nodes_[i]);
      }
      sum += 0.5 * width * part;
    }
    return sum;
  }

 private:
  std::vector<double> nodes_;
  std::vector<double> weights_;
};

}  // namespace harc::walker_arbitration::test
