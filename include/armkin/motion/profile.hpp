#pragma once
// One joint moving rest to rest: the time-optimal profile under speed, acceleration and jerk
// limits (7-phase S-curve; a trapezoid when the jerk is unlimited), and the quintic polynomial.
#include <array>
#include <vector>

namespace armkin {

/// A polynomial piece of one coordinate's motion, from time `start` (s) to the next piece's start:
/// x(t) = c[0] + c[1] tau + ... + c[5] tau^5 with tau = t - start (x in rad or m).
struct MotionPiece {
  double start = 0.0;
  std::array<double, 6> c{};
};

/// Phase durations (s) of a rest-to-rest S-curve: jerk for `jerk_time`, constant acceleration for
/// `accel_time`, jerk back to zero acceleration for `jerk_time`, cruise at `peak_velocity` for
/// `cruise_time`, then the mirror image. jerk_time is 0 for a trapezoid (unlimited jerk).
struct RestToRest {
  double peak_velocity = 0.0;      ///< > 0 unless the distance is 0; units/s
  double peak_acceleration = 0.0;  ///< units/s^2
  double jerk_time = 0.0;
  double accel_time = 0.0;
  double cruise_time = 0.0;
  /// Total time, s: 4 jerk_time + 2 accel_time + cruise_time.
  double duration() const { return 4.0 * jerk_time + 2.0 * accel_time + cruise_time; }
};

/// The shortest rest-to-rest motion over |distance| (units) under speed v, acceleration a and jerk
/// j (all > 0; v and one of a, j may be +inf; j = +inf gives a trapezoid). distance 0: all zero.
RestToRest fastest_rest_to_rest(double distance, double v, double a, double j);

/// The rest-to-rest motion over |distance| that takes exactly `duration` s (>= the fastest one's:
/// shorter durations give the fastest one), under the same limits: the acceleration and jerk
/// phases keep a and j, the cruise speed drops. Used to make every joint arrive together.
RestToRest rest_to_rest_in(double distance, double duration, double v, double a, double j);

/// Appends the pieces of `profile` from x0 by `distance` (its sign gives the direction) starting at
/// time t0 (s). Phases of zero length are left out; the first piece starts at t0 with c[0] = x0.
void append_rest_to_rest(const RestToRest& profile, double x0, double distance, double t0,
                         std::vector<MotionPiece>& pieces);

/// Peak |velocity|, |acceleration| and |jerk| of the quintic rest-to-rest motion over distance d in
/// time T are kQuinticPeakVelocity d / T, kQuinticPeakAcceleration d / T^2, kQuinticPeakJerk d /
/// T^3.
inline constexpr double kQuinticPeakVelocity = 1.875;
inline constexpr double kQuinticPeakAcceleration = 5.773502691896258;  // 10 / sqrt(3)
inline constexpr double kQuinticPeakJerk = 60.0;

/// The quintic x0 -> x0 + distance in `duration` s (> 0) with zero velocity and acceleration at
/// both ends, as one piece starting at t0.
MotionPiece quintic_rest_to_rest(double x0, double distance, double duration, double t0);

/// The shortest quintic rest-to-rest time (s) over |distance| within v, a and j (each > 0, +inf
/// for none).
double quintic_min_duration(double distance, double v, double a, double j);

}  // namespace armkin
