#pragma once
// The residual check of closed-form branches in vector lanes, written once for two kernels: lanes
// of four branches of one target (branch_residuals.cpp) and lanes of targets (the batch kernels,
// batch_choice.hpp). Include only from the kernels' translation units (ARMKIN_CLONES or per
// instruction set): everything is inlined. Internal to armkin.
#include "../../detail/lanes.hpp"

namespace armkin::detail::lane {

/// The product of exponentials at each lane's joint values (c[i], s[i]: cosine and sine of joint
/// i; axes and points 3 x 6, Mt T_root_tip's translation at q = 0) against each lane's target:
/// A = R_T M_R^T (row-major) and Tt the target's translation, one for all lanes (Scalar double)
/// or one per lane (L). Gives |p_T - p_tip|^2, and the squared sine and the cosine of the
/// orientation error.
template <class L, class Scalar>
[[gnu::always_inline]] inline void residual_lanes(const double* axes, const double* points,
                                                  const double* Mt, const Scalar* A,
                                                  const Scalar* Tt, const L* s, const L* c, L& pos2,
                                                  L& sin2, L& cos_err) {
  const L one = L{} + 1.0, zero = L{};
  L R[9] = {one, zero, zero, zero, one, zero, zero, zero, one};  // row-major
  L t[3] = {zero, zero, zero};
  for (int i = 0; i < 6; ++i) {
    const double hx = axes[3 * i], hy = axes[3 * i + 1], hz = axes[3 * i + 2];
    const L si = s[i], ci = c[i];
    const L v = one - ci;
    // Rodrigues: Ri = c I + v h h^T + s [h]x.
    const L Ri[9] = {ci + v * (hx * hx),      v * (hx * hy) - si * hz, v * (hx * hz) + si * hy,
                     v * (hx * hy) + si * hz, ci + v * (hy * hy),      v * (hy * hz) - si * hx,
                     v * (hx * hz) - si * hy, v * (hy * hz) + si * hx, ci + v * (hz * hz)};
    const double px = points[3 * i], py = points[3 * i + 1], pz = points[3 * i + 2];
    // d = p - Ri p, then t += R d, R = R Ri.
    L d[3];
    for (int r = 0; r < 3; ++r) {
      d[r] = points[3 * i + r] - (Ri[3 * r] * px + Ri[3 * r + 1] * py + Ri[3 * r + 2] * pz);
    }
    L next[9];
    for (int r = 0; r < 3; ++r) {
      t[r] += R[3 * r] * d[0] + R[3 * r + 1] * d[1] + R[3 * r + 2] * d[2];
      for (int col = 0; col < 3; ++col) {
        next[3 * r + col] =
            R[3 * r] * Ri[col] + R[3 * r + 1] * Ri[3 + col] + R[3 * r + 2] * Ri[6 + col];
      }
    }
    for (int k = 0; k < 9; ++k) R[k] = next[k];
  }
  // Position: p_tip = R M_t + t. Orientation: E = A R^T.
  L e2 = zero;
  for (int r = 0; r < 3; ++r) {
    const L e = Tt[r] - (R[3 * r] * Mt[0] + R[3 * r + 1] * Mt[1] + R[3 * r + 2] * Mt[2] + t[r]);
    e2 += e * e;
  }
  L E[9];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      E[3 * a + b] =
          A[3 * a] * R[3 * b] + A[3 * a + 1] * R[3 * b + 1] + A[3 * a + 2] * R[3 * b + 2];
    }
  }
  const L wx = E[7] - E[5], wy = E[2] - E[6], wz = E[3] - E[1];
  pos2 = e2;
  sin2 = (wx * wx + wy * wy + wz * wz) * 0.25;
  cos_err = (E[0] + E[4] + E[8] - 1.0) * 0.5;
}

}  // namespace armkin::detail::lane
