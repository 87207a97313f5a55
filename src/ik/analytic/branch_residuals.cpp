#include "branch_residuals.hpp"

#include <cmath>

#include "../../detail/lanes.hpp"

namespace armkin::detail {

namespace {

constexpr int kLanes = 4;

Lane4 splat(double v) {
  return Lane4{v, v, v, v};
}

/// One group of four branches: s[i * 4 + l] and c[i * 4 + l] are the sine and cosine of joint i
/// of branch lane l. Writes |p_T - p_tip|^2, and the squared sine and the cosine of the
/// orientation error.
ARMKIN_CLONES void group_residuals(const double* axes, const double* points, const double* Mt,
                                   const double* A, const double* Tt, const double* s,
                                   const double* c, double* pos2, double* sin_err,
                                   double* cos_err) {
  const Lane4 one = splat(1.0), zero = splat(0.0);
  Lane4 R[9] = {one, zero, zero, zero, one, zero, zero, zero, one};  // row-major
  Lane4 t[3] = {zero, zero, zero};
  for (int i = 0; i < 6; ++i) {
    const double hx = axes[3 * i], hy = axes[3 * i + 1], hz = axes[3 * i + 2];
    const Lane4 si = load4(s + kLanes * i), ci = load4(c + kLanes * i);
    const Lane4 v = one - ci;
    // Rodrigues: Ri = c I + v h h^T + s [h]x.
    const Lane4 Ri[9] = {ci + v * (hx * hx),      v * (hx * hy) - si * hz, v * (hx * hz) + si * hy,
                         v * (hx * hy) + si * hz, ci + v * (hy * hy),      v * (hy * hz) - si * hx,
                         v * (hx * hz) - si * hy, v * (hy * hz) + si * hx, ci + v * (hz * hz)};
    const double px = points[3 * i], py = points[3 * i + 1], pz = points[3 * i + 2];
    // d = p - Ri p, then t += R d, R = R Ri.
    Lane4 d[3];
    for (int r = 0; r < 3; ++r) {
      d[r] = splat(points[3 * i + r]) - (Ri[3 * r] * px + Ri[3 * r + 1] * py + Ri[3 * r + 2] * pz);
    }
    Lane4 next[9];
    for (int r = 0; r < 3; ++r) {
      t[r] += R[3 * r] * d[0] + R[3 * r + 1] * d[1] + R[3 * r + 2] * d[2];
      for (int col = 0; col < 3; ++col) {
        next[3 * r + col] =
            R[3 * r] * Ri[col] + R[3 * r + 1] * Ri[3 + col] + R[3 * r + 2] * Ri[6 + col];
      }
    }
    for (int k = 0; k < 9; ++k) R[k] = next[k];
  }
  // Position: p_tip = R M_t + t. Orientation: E = A R^T with A = R_T M_R^T.
  Lane4 e2 = zero;
  for (int r = 0; r < 3; ++r) {
    const Lane4 e =
        splat(Tt[r]) - (R[3 * r] * Mt[0] + R[3 * r + 1] * Mt[1] + R[3 * r + 2] * Mt[2] + t[r]);
    e2 += e * e;
  }
  Lane4 E[9];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      E[3 * a + b] =
          A[3 * a] * R[3 * b] + A[3 * a + 1] * R[3 * b + 1] + A[3 * a + 2] * R[3 * b + 2];
    }
  }
  const Lane4 wx = E[7] - E[5], wy = E[2] - E[6], wz = E[3] - E[1];
  store4(pos2, e2);
  store4(sin_err, (wx * wx + wy * wy + wz * wz) * 0.25);  // sin^2 for now
  store4(cos_err, (E[0] + E[4] + E[8] - 1.0) * 0.5);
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
