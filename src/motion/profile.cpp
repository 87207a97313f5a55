// Rest-to-rest profiles of one coordinate: closed forms of the time-optimal S-curve and the
// quintic; see docs/motion.md for the derivations.
#include "armkin/motion/profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace armkin {

namespace {

/// The acceleration half of a profile that reaches peak speed vp (> 0) from rest.
RestToRest accelerate_to(double vp, double a, double j) {
  RestToRest r;
  r.peak_velocity = vp;
  if (std::isinf(j)) {  // trapezoid: the acceleration jumps to a
    r.peak_acceleration = a;
    r.accel_time = vp / a;
  } else if (vp * j >= a * a) {  // the acceleration reaches a and stays there a while
    r.peak_acceleration = a;
    r.jerk_time = a / j;
    r.accel_time = vp / a - a / j;
  } else {  // the acceleration peaks below a
    r.jerk_time = std::sqrt(vp / j);
    r.peak_acceleration = j * r.jerk_time;
  }
  return r;
}

/// Time from rest to speed vp (s): the acceleration half of the profile.
double accel_half(const RestToRest& r) {
  return 2.0 * r.jerk_time + r.accel_time;
}

/// Completes the profile at peak speed vp with the cruise that covers distance d.
RestToRest with_cruise(double d, double vp, double a, double j) {
  RestToRest r = accelerate_to(vp, a, j);
  r.cruise_time = std::max(0.0, d / vp - accel_half(r));
  return r;
}

/// Smaller positive root s of 2 s^3 / sqrt(j) - T s^2 + d = 0 in (0, hi], where the left side
/// goes from d > 0 at 0 to <= 0 at hi and decreases: Newton's method kept inside a bracket.
double smaller_cubic_root(double d, double T, double j, double hi) {
  const double rj = 1.0 / std::sqrt(j);
  double lo = 0.0;
  double s = hi;
  for (int it = 0; it < 100; ++it) {
    const double g = 2.0 * rj * s * s * s - T * s * s + d;
    if (g > 0.0)
      lo = s;
    else
      hi = s;
    const double dg = 6.0 * rj * s * s - 2.0 * T * s;
    double next = dg < 0.0 ? s - g / dg : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 1e-16 * s) return next;
    s = next;
  }
  return s;
}

}  // namespace

RestToRest fastest_rest_to_rest(double distance, double v, double a, double j) {
  const double d = std::abs(distance);
  if (d == 0.0) return {};
  if (std::isfinite(v)) {
    const RestToRest at_v = accelerate_to(v, a, j);
    if (v * accel_half(at_v) <= d) return with_cruise(d, v, a, j);
  }
  // No cruise: the peak speed vp covers d in the two halves, vp * accel_half(vp) = d.
  if (std::isfinite(a)) {
    const double r = std::isinf(j) ? 0.0 : a * (a / j);
    const double vp = 2.0 * d * a / (r + std::sqrt(r * r + 4.0 * d * a));
    if (std::isinf(j) || vp * j >= a * a) return with_cruise(d, std::min(vp, v), a, j);
  }
  const double vp = std::cbrt(d * d * j / 4.0);
  return with_cruise(d, std::min(vp, v), a, j);
}

RestToRest rest_to_rest_in(double distance, double duration, double v, double a, double j) {
  const double d = std::abs(distance);
  const RestToRest fastest = fastest_rest_to_rest(d, v, a, j);
  if (d == 0.0 || !(duration > fastest.duration())) return fastest;
  // Peak speed vp with accel_half(vp) + d / vp = duration (decreasing in vp up to the fastest's).
  double vp = 0.0;
  bool found = false;
  if (std::isfinite(a)) {
    const double B = duration - (std::isinf(j) ? 0.0 : a / j);
    const double disc = B * B - 4.0 * d / a;
    if (B > 0.0 && disc >= -1e-12 * B * B) {  // a real root (up to rounding)
      vp = 2.0 * d / (B + std::sqrt(std::max(0.0, disc)));
      found = std::isinf(j) || vp * j >= a * a;
    }
  }
  if (!found) {  // acceleration below a: s = sqrt(vp) solves 2 s^3 / sqrt(j) - T s^2 + d = 0
    const double hi = std::min(duration * std::sqrt(j) / 3.0, a / std::sqrt(j));
    const double s = smaller_cubic_root(d, duration, j, hi);
    vp = s * s;
  }
  return with_cruise(d, std::min(vp, fastest.peak_velocity), a, j);
}

void append_rest_to_rest(const RestToRest& r, double x0, double distance, double t0,
                         std::vector<MotionPiece>& pieces) {
  const double sign = distance < 0.0 ? -1.0 : 1.0;
  const double jerk = sign * (r.jerk_time > 0.0 ? r.peak_acceleration / r.jerk_time : 0.0);
  const double acc = sign * r.peak_acceleration;
  const double vel = sign * r.peak_velocity;
  // Each phase: duration, and the acceleration and jerk it starts with; position and speed carry
  // over (the speed set exactly at the cruise, the position of the second half from the goal).
  struct Phase {
    double T, a, j;
  };
  const Phase phases[7] = {{r.jerk_time, 0.0, jerk},  {r.accel_time, acc, 0.0},
                           {r.jerk_time, acc, -jerk}, {r.cruise_time, 0.0, 0.0},
                           {r.jerk_time, 0.0, -jerk}, {r.accel_time, -acc, 0.0},
                           {r.jerk_time, -acc, jerk}};
  const double half = 0.5 * r.peak_velocity * accel_half(r);
  double x = x0, v = 0.0, t = t0;
  for (int k = 0; k < 7; ++k) {
    const Phase& ph = phases[k];
    if (k == 3) v = vel;
    if (k == 4) x = x0 + distance - sign * half;
    if (ph.T <= 0.0) continue;
    MotionPiece piece;
    piece.start = t;
    piece.c = {x, v, 0.5 * ph.a, ph.j / 6.0, 0.0, 0.0};
    pieces.push_back(piece);
    const double T = ph.T;
    x += T * (v + T * (0.5 * ph.a + T * ph.j / 6.0));
    v += T * (ph.a + 0.5 * T * ph.j);
    t += T;
  }
}

MotionPiece quintic_rest_to_rest(double x0, double distance, double duration, double t0) {
  const double T = duration;
  MotionPiece piece;
  piece.start = t0;
  piece.c = {x0,
             0.0,
             0.0,
             10.0 * distance / (T * T * T),
             -15.0 * distance / (T * T * T * T),
             6.0 * distance / (T * T * T * T * T)};
  return piece;
}

double quintic_min_duration(double distance, double v, double a, double j) {
  const double d = std::abs(distance);
  return std::max({kQuinticPeakVelocity * d / v, std::sqrt(kQuinticPeakAcceleration * d / a),
                   std::cbrt(kQuinticPeakJerk * d / j)});
}

}  // namespace armkin
