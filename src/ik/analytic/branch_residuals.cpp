#include "branch_residuals.hpp"

#include <cmath>

#include "../../detail/lanes.hpp"
#include "residual_lanes.hpp"

namespace armkin::detail {

namespace {

constexpr int kLanes = 4;

/// One group of four branches: s[i * 4 + l] and c[i * 4 + l] are the sine and cosine of joint i
/// of branch lane l. Writes |p_T - p_tip|^2, and the squared sine and the cosine of the
/// orientation error.
ARMKIN_CLONES void group_residuals(const double* axes, const double* points, const double* Mt,
                                   const double* A, const double* Tt, const double* s,
                                   const double* c, double* pos2, double* sin_err,
                                   double* cos_err) {
  Lane4v sl[6], cl[6];
  for (int i = 0; i < 6; ++i) sl[i] = load4(s + kLanes * i), cl[i] = load4(c + kLanes * i);
  Lane4v e2, sin2, cosine;
  lane::residual_lanes(axes, points, Mt, A, Tt, sl, cl, e2, sin2, cosine);
  store4(pos2, e2);
  store4(sin_err, sin2);  // sin^2 for now
  store4(cos_err, cosine);
}

}  // namespace

void branch_residuals(const ResidualChain& chain, const double (*c)[6], const double (*s)[6],
                      int count, const Eigen::Isometry3d& T, double* position_m,
                      double* orientation_rad) {
  double axes[18], points[18];
  for (int i = 0; i < 6; ++i) {
    for (int r = 0; r < 3; ++r) {
      axes[3 * i + r] = chain.h[i][r];
      points[3 * i + r] = chain.p[i][r];
    }
  }
  const Eigen::Matrix3d A = T.linear() * chain.M.linear().transpose();
  double A_rows[9], Mt[3], Tt[3];
  for (int r = 0; r < 3; ++r) {
    Mt[r] = chain.M.translation()[r];
    Tt[r] = T.translation()[r];
    for (int k = 0; k < 3; ++k) A_rows[3 * r + k] = A(r, k);
  }
  for (int g = 0; g < count; g += kLanes) {
    // Joint-major sines and cosines of four branches (the missing ones repeat the last).
    double sines[6 * kLanes], cosines[6 * kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const int b = g + l < count ? g + l : count - 1;
      for (int i = 0; i < 6; ++i) {
        sines[kLanes * i + l] = s[b][i];
        cosines[kLanes * i + l] = c[b][i];
      }
    }
    double pos2[kLanes], sin2[kLanes], cosine[kLanes];
    group_residuals(axes, points, Mt, A_rows, Tt, sines, cosines, pos2, sin2, cosine);
    for (int l = 0; l < kLanes && g + l < count; ++l) {
      position_m[g + l] = std::sqrt(pos2[l]);
      const double sine = std::sqrt(sin2[l]);
      // Below 1e-6 the angle is its sine to 1e-13 relative: no atan2 for a solved branch.
      orientation_rad[g + l] = cosine[l] > 0.0 && sine < 1e-6 ? sine : std::atan2(sine, cosine[l]);
    }
  }
}

}  // namespace armkin::detail
