#include "harc/skeleton/dct.hpp"

#include <cmath>
#include <string>

#include "harc/skeleton/error.hpp"

namespace harc::skeleton {

Eigen::MatrixXd dct_basis(int n, int c) {
  if (n < 1 || c < 1 || c > n)
    throw SkeletonError("dct_basis: need 1 <= c <= n, got n=" + std::to_string(n) +
                        " c=" + std::to_string(c));
  const double pi = 3.14159265358979323846;
  Eigen::MatrixXd B(n, c);
  for (int k = 0; k < c; ++k) {
    const double s = std::sqrt((k == 0 ? 1.0 : 2.0) / n);
    for (int t = 0; t < n; ++t) B(t, k) = s * std::cos(pi * (t + 0.5) * k / n);
  }
  return B;
}

}  // namespace harc::skeleton
