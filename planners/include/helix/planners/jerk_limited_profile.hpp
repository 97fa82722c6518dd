// One joint of the jerk-limited trajectory generator (jerk_limited_trajectory.hpp): motions of
// a triple integrator p''' = j with |v| <= v_max, |a| <= a_max, |j| <= j_max, from any state
// (p0, v0, a0) to (p_target, v_target, 0).
//
// The method follows Berscheid & Kroeger, "Jerk-limited Real-time Trajectory Generation with
// Arbitrary Target States", RSS 2021 (the Ruckig paper): a brake pre-trajectory first when the
// start is outside the limits or cannot stay inside them (their Sec. IV-A), then each joint's
// time-optimal profile from bang-bang jerk phases (Sec. IV-B), then one common duration and
// a profile of exactly that duration for every other joint (Sec. IV-C, IV-D). With a target
// acceleration of 0 the extremal profiles reduce to one shape, which we compute differently
// from the paper (it solves a polynomial per limit case for the position; we parametrise by the
// duration, which gives every case in closed form):
//
//   For a fixed duration T, the positions a joint can reach at T in the target state (v_target,
//   0) form an interval [P_min(T), P_max(T)]: the constraints are convex in the jerk signal and
//   the dynamics are linear, so any convex combination of two feasible jerk signals is feasible
//   and reaches the same combination of end positions. P_max(T) is a maximum-distance problem
//   whose optimal jerk is bang-bang with the sign pattern + - + (Pontryagin: the switching
//   function is a convex parabola), with holds at +a_max, at +v_max (a = 0) and at -a_max
//   inserted where a limit is reached: the seven phases
//
//       +j | hold +a_max | -j | cruise at +v_max | -j | hold -a_max | +j
//
//   Which holds are present is decided by T; each case gives the phase durations in closed
//   form from the two end conditions (velocity change, duration). P_min(T) is the mirror image.
//   With v_target = 0, a motion that arrives early can wait at the target, so the interval only
//   grows with T: the shortest duration is the first T at which P_max(T) (or P_min(T)) reaches
//   the target (a monotone root, closed form in the common cases, Brent's method otherwise),
//   and any longer duration is feasible. The profile of a given duration T is the blend
//   lambda * (P_max profile) + (1 - lambda) * (P_min profile) whose end position is the target:
//   inside every limit by convexity, exact at both ends.
//
// Everything here is header-only, allocation-free and returns statuses (false) instead of
// throwing; times in s, positions in rad (or m for a prismatic joint).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace helix::otg {

struct AxisLimits {
  double v_max = 0.0;  // rad/s
  double a_max = 0.0;  // rad/s^2
  double j_max = 0.0;  // rad/s^3
};

struct AxisState {
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
};

// Constant jerk j from time t0 (since the motion began) on, starting in state (p, v, a).
struct JerkSegment {
  double t0 = 0.0;
  double p = 0.0;
  double v = 0.0;
  double a = 0.0;
  double j = 0.0;
};

inline AxisState advance(const AxisState& s, double jerk, double t) {
  return {s.p + t * (s.v + t * (0.5 * s.a + t * jerk / 6.0)), s.v + t * (s.a + 0.5 * jerk * t), s.a + jerk * t};
}

inline AxisState state_at(const JerkSegment& s, double t) { return advance({s.p, s.v, s.a}, s.j, t - s.t0); }

// An axis's state and jerk at t on its `count` (> 0) segments: the last segment that starts at
// or before t (the first one before it starts, the last one after it ends). The one sampler of
// the generator's plans and of the waypoint trajectories.
struct AxisSample {
  AxisState state;
  double jerk = 0.0;
};
inline AxisSample sample_segments(const JerkSegment* segments, int count, double t) {
  int k = count - 1;
  while (k > 0 && segments[k].t0 > t) --k;
  return {state_at(segments[k], t), segments[k].j};
}

// Up to Capacity phases of constant jerk, back to back.
template <int Capacity>
struct Phases {
  std::array<double, Capacity> t{};  // durations, >= 0
  std::array<double, Capacity> j{};  // jerks
  int count = 0;

  void push(double duration, double jerk) {
    t[static_cast<size_t>(count)] = duration;
    j[static_cast<size_t>(count)] = jerk;
    ++count;
  }
  void append(const Phases<3>& other) {
    for (int i = 0; i < other.count; ++i) push(other.t[static_cast<size_t>(i)], other.j[static_cast<size_t>(i)]);
  }
  double duration() const {
    double sum = 0.0;
    for (int i = 0; i < count; ++i) sum += t[static_cast<size_t>(i)];
    return sum;
  }
  AxisState run(AxisState s) const {
    for (int i = 0; i < count; ++i) s = advance(s, j[static_cast<size_t>(i)], t[static_cast<size_t>(i)]);
    return s;
  }
};

using SevenPhases = Phases<7>;

// The velocity a state reaches when its acceleration is ramped straight to 0 at full jerk.
inline double velocity_at_zero_acceleration(double v, double a, double j_max) {
  return v + a * std::abs(a) / (2.0 * j_max);
}

// The shortest change from (v0, a0), |a0| <= a_max, to velocity v1 at zero acceleration: jerk
// +j, a hold at +a_max when the change needs it, jerk -j (always three phases, some of zero
// length); the mirror image when v1 lies below the velocity reached by ramping a0 to 0.
inline Phases<3> velocity_change(double v0, double a0, double v1, const AxisLimits& l) {
  const double J = l.j_max;
  const double A = l.a_max;
  const double v_natural = velocity_at_zero_acceleration(v0, a0, J);
  Phases<3> ph;
  // v1 at (within rounding of) the velocity the ramp of a0 to 0 ends at: that ramp alone. Here
  // the durations of both branches below have a square-root singularity (a change of 1e-18 in
  // v1 moves them by 1e-11 s), and the ramp keeps a problem and its mirror image consistent.
  if (std::abs(v1 - v_natural) <= 8.0 * std::numeric_limits<double>::epsilon() *
                                       (std::abs(v0) + std::abs(v1) + a0 * a0 / (2.0 * J))) {
    const double s = a0 >= 0.0 ? 1.0 : -1.0;
    ph.push(0.0, s * J);
    ph.push(0.0, 0.0);
    ph.push(std::abs(a0) / J, -s * J);
    return ph;
  }
  const double s = v1 >= v_natural ? 1.0 : -1.0;
  const double dv = s * (v1 - v0);  // in the frame where the change goes up
  const double a = s * a0;
  const double peak = std::sqrt(std::max(0.0, J * dv + 0.5 * a * a));
  if (peak <= A) {
    ph.push(std::max(0.0, (peak - a) / J), s * J);
    ph.push(0.0, 0.0);
    ph.push(peak / J, -s * J);
  } else {
    ph.push(std::max(0.0, (A - a) / J), s * J);
    ph.push(std::max(0.0, (dv - (2.0 * A * A - a * a) / (2.0 * J)) / A), 0.0);
    ph.push(A / J, -s * J);
  }
  return ph;
}

// The shortest rest-to-rest duration over a distance d (the classic double-S profile).
inline double rest_to_rest_duration(double d, const AxisLimits& l) {
  const double J = l.j_max;
  const double A = l.a_max;
  const double V = l.v_max;
  d = std::abs(d);
  if (d == 0.0) return 0.0;
  // Speeding up from rest to vp and slowing back down, with no cruise, covers vp * change(vp).
  const auto change = [&](double vp) { return vp * J <= A * A ? 2.0 * std::sqrt(vp / J) : vp / A + A / J; };
  if (V * change(V) <= d) return 2.0 * change(V) + (d - V * change(V)) / V;
  const double v_ramp = A * A / J;  // the largest change that never holds at a_max
  double vp = 0.0;
  if (v_ramp * change(v_ramp) >= d) {
    vp = std::cbrt(0.25 * d * d * J);  // d = 2 vp^(3/2) / sqrt(J)
  } else {
    vp = 0.5 * A * (std::sqrt(A * A / (J * J) + 4.0 * d / A) - A / J);  // d = vp^2 / A + vp A / J
  }
  return 2.0 * change(vp);
}

// --- The extremal profiles of a fixed duration ---

// Constraint violations below this (relative to the limits and the duration) are rounding: a
// case at the boundary of the next one computes its zero-length phase as -1e-16.
inline constexpr double kCaseTolerance = 1e-10;
// When no case is inside the tolerance (a duration exactly at a case boundary, computed in
// floating point), the least violating one up to this is taken, its phases clamped.
inline constexpr double kLooseCaseTolerance = 1e-7;

struct Extremal {
  SevenPhases phases;  // jerk pattern + 0 - 0 - 0 + (for the farthest profile)
  double p_end = 0.0;  // end position, relative to the start
};

namespace detail {

struct Candidate {
  SevenPhases phases;
  double violation = std::numeric_limits<double>::infinity();
  double p_end = 0.0;
};

// The seven phases without a cruise, from the acceleration peak ap (after the first +j ramp,
// held for t2 when ap = a_max), the trough aq (held for t6 when aq = -a_max).
inline Candidate without_cruise(double v0, double a0, double vf, double T, double ap, double aq, double t2,
                                double t6, const AxisLimits& l) {
  const double J = l.j_max;
  const double A = l.a_max;
  const double V = l.v_max;
  const double t1 = (ap - a0) / J;
  const double t3 = (ap - aq) / J;
  const double t7 = -aq / J;
  const double time_scale = std::max(T, A / J);
  Candidate c;
  double v = 0.0;
  v = std::max({v, -t1, -t2, -t3, -t6, -t7}) / time_scale;
  v = std::max({v, (ap - A) / A, (-A - aq) / A});
  c.phases.push(std::max(0.0, t1), J);
  c.phases.push(std::max(0.0, t2), 0.0);
  c.phases.push(std::max(0.0, t3), -J);
  c.phases.push(0.0, 0.0);
  c.phases.push(0.0, -J);
  c.phases.push(std::max(0.0, t6), 0.0);
  c.phases.push(std::max(0.0, t7), J);
  // The velocity peaks where the descent crosses a = 0 and dips where the first ramp does.
  AxisState s = advance({0.0, v0, a0}, J, c.phases.t[0]);
  s = advance(s, 0.0, c.phases.t[1]);
  if (s.a > 0.0 && aq < 0.0) v = std::max(v, (s.v + s.a * s.a / (2.0 * J) - V) / V);
  if (a0 < 0.0 && s.a > 0.0) v = std::max(v, (-V - (v0 - a0 * a0 / (2.0 * J))) / V);
  if (v <= kLooseCaseTolerance) {
    // The end state from the phases themselves: catches a case whose closed form lost digits.
    const AxisState end = c.phases.run({0.0, v0, a0});
    c.p_end = end.p;
    v = std::max({v, std::abs(end.v - vf) / V, std::abs(end.a) / A});
  }
  c.violation = v;
  return c;
}

// Speed up to +v_max, cruise, change to vf.
inline Candidate with_cruise(double v0, double a0, double vf, double T, const AxisLimits& l) {
  const double V = l.v_max;
  Candidate c;
  const Phases<3> up = velocity_change(v0, a0, V, l);
  const Phases<3> down = velocity_change(V, 0.0, vf, l);
  const double cruise = T - up.duration() - down.duration();
  const double time_scale = std::max(T, l.a_max / l.j_max);
  double v = std::max(0.0, -cruise / time_scale);
  v = std::max(v, (velocity_at_zero_acceleration(v0, a0, l.j_max) - V) / V);  // the speed-up is the + - kind
  c.phases.append(up);
  c.phases.push(std::max(0.0, cruise), 0.0);
  c.phases.append(down);
  c.violation = v;
  if (v <= kLooseCaseTolerance) c.p_end = c.phases.run({0.0, v0, a0}).p;
  return c;
}

}  // namespace detail

// Of all motions of duration T from (0, v0, a0) (a start that can stay inside the limits, see
// brake_into_limits) to velocity vf at zero acceleration, the one that ends farthest in +p.
// False when T is shorter than the velocity change itself needs.
inline bool farthest(double v0, double a0, double vf, double T, const AxisLimits& l, Extremal& out) {
  const double J = l.j_max;
  const double A = l.a_max;
  const double dv = vf - v0;
  // At most one case is valid for a given T (10^6 random durations: never two with different
  // end positions), so the first valid one is the answer; the cases are tried in the order
  // they are most often met. Near a boundary between two cases rounding can push both just
  // outside the tolerance: then the least violating one is taken.
  detail::Candidate fallback;
  const auto take = [&](const detail::Candidate& k) {
    if (k.violation <= kCaseTolerance) {
      out.phases = k.phases;
      out.p_end = k.p_end;
      return true;
    }
    if (k.violation < fallback.violation) fallback = k;
    return false;
  };
  // At the velocity change's own duration it is the only motion (and the no-hold case below
  // degenerates to 0 / 0 there when that change is one ramp of the acceleration to 0).
  {
    const Phases<3> change = velocity_change(v0, a0, vf, l);
    if (T <= change.duration() * (1.0 + 1e-12)) {
      out.phases = SevenPhases{};
      for (int i = 0; i < 3; ++i) out.phases.push(change.t[static_cast<size_t>(i)], change.j[static_cast<size_t>(i)]);
      for (int i = 3; i < 7; ++i) out.phases.push(0.0, 0.0);
      out.p_end = change.run({0.0, v0, a0}).p;
      return T >= change.duration() * (1.0 - 1e-12);
    }
  }
  // A cruise at +v_max.
  if (take(detail::with_cruise(v0, a0, vf, T, l))) return true;
  // Both holds: their difference from the velocity change, their sum from the duration.
  {
    const double D = (dv + a0 * a0 / (2.0 * J)) / A;
    const double W = T - (4.0 * A - a0) / J;
    if (take(detail::without_cruise(v0, a0, vf, T, A, -A, 0.5 * (W + D), 0.5 * (W - D), l))) return true;
  }
  // No hold: ap - aq and ap + aq follow from the duration and the velocity change.
  const double S = 0.5 * (J * T + a0);
  if (S > 0.0) {
    // S -> 0 only where the velocity change is one ramp of a0 < 0 to 0, and there the
    // numerator is 0 too: within rounding of it, the sum is 0.
    const double num = J * dv + 0.5 * a0 * a0;
    const double sum = S > 1e-9 * (A + std::abs(a0)) ? num / S : 0.0;
    if (take(detail::without_cruise(v0, a0, vf, T, 0.5 * (S + sum), 0.5 * (sum - S), 0.0, 0.0, l))) return true;
  }
  // Hold at +a_max: aq^2 - 2 A aq + (J dv + A^2 + a0^2/2 - A J T - A a0) = 0.
  const double disc0 = A * J * T + A * a0 - J * dv - 0.5 * a0 * a0;
  if (disc0 >= -kCaseTolerance * A * A) {
    const double aq = A - std::sqrt(std::max(0.0, disc0));
    if (take(detail::without_cruise(v0, a0, vf, T, A, aq, T - (2.0 * A - a0 - 2.0 * aq) / J, 0.0, l))) return true;
  }
  // Hold at -a_max: ap^2 + 2 A ap + (A^2 - a0^2/2 - A J T - A a0 - J dv) = 0.
  const double disc1 = 0.5 * a0 * a0 + A * J * T + A * a0 + J * dv;
  if (disc1 >= -kCaseTolerance * A * A) {
    const double ap = -A + std::sqrt(std::max(0.0, disc1));
    if (take(detail::without_cruise(v0, a0, vf, T, ap, -A, 0.0, T - (2.0 * ap - a0 + 2.0 * A) / J, l))) return true;
  }
  if (!(fallback.violation <= kLooseCaseTolerance)) return false;
  out.phases = fallback.phases;
  out.p_end = fallback.p_end;
  return true;
}

// The mirror image: the motion of duration T that ends farthest in -p.
inline bool nearest(double v0, double a0, double vf, double T, const AxisLimits& l, Extremal& out) {
  if (!farthest(-v0, -a0, -vf, T, l, out)) return false;
  for (int i = 0; i < out.phases.count; ++i) out.phases.j[static_cast<size_t>(i)] = -out.phases.j[static_cast<size_t>(i)];
  out.p_end = -out.p_end;
  return true;
}

// --- Brake pre-trajectory ---

// A state from which the limits can be kept: |a| <= a_max, |v| <= v_max, and ramping the
// acceleration to 0 at full jerk does not carry the velocity past the limit.
inline bool can_stay_inside(const AxisState& s, const AxisLimits& l, double tolerance = kCaseTolerance) {
  const double v_stop = velocity_at_zero_acceleration(s.v, s.a, l.j_max);
  return std::abs(s.a) <= l.a_max * (1.0 + tolerance) && std::abs(s.v) <= l.v_max * (1.0 + tolerance) &&
         std::abs(v_stop) <= l.v_max * (1.0 + tolerance);
}

// Brings a start that is outside the limits, or will be whatever the jerk (moving toward the
// velocity limit faster than the jerk can stop its acceleration), back to a state that can stay
// inside: an acceleration beyond a_max is ramped back at full jerk; a velocity that would pass
// v_max is changed to exactly v_max at zero acceleration in the shortest time; a velocity beyond
// v_max that is already turning back is ramped until it is at the limit. Appends the phases
// (up to 8) and returns the state it ends in; the phases themselves are outside the limits
// (that is what makes the start one that needs them). Each step strictly reduces what is
// violated, so three rounds suffice.
inline AxisState brake_into_limits(AxisState s, const AxisLimits& l, Phases<8>& out) {
  const double J = l.j_max;
  const double A = l.a_max;
  const double V = l.v_max;
  for (int round = 0; round < 3 && !can_stay_inside(s, l); ++round) {
    if (std::abs(s.a) > A) {
      const double jerk = s.a > 0.0 ? -J : J;
      const double t = (std::abs(s.a) - A) / J;
      out.push(t, jerk);
      s = advance(s, jerk, t);
      s.a = std::copysign(A, s.a);
      continue;
    }
    const double v_stop = velocity_at_zero_acceleration(s.v, s.a, J);
    if (std::abs(v_stop) > V * (1.0 + kCaseTolerance)) {
      const double target = std::copysign(V, v_stop);
      const Phases<3> change = velocity_change(s.v, s.a, target, l);
      for (int i = 0; i < change.count; ++i) out.push(change.t[static_cast<size_t>(i)], change.j[static_cast<size_t>(i)]);
      s = change.run(s);
      s.v = target;
      s.a = 0.0;
      continue;
    }
    // |v| > V, but its acceleration already points back and stops short of -V: ramp the
    // acceleration toward 0 until the velocity is at the limit.
    const double sign = s.v > 0.0 ? 1.0 : -1.0;
    const double over = sign * s.v - V;  // > 0
    const double a = sign * s.a;         // < 0
    const double t = (-a - std::sqrt(std::max(0.0, a * a - 2.0 * J * over))) / J;
    out.push(t, sign * J);
    s = advance(s, sign * J, t);
    s.v = sign * V;
  }
  return s;
}

// --- Shortest duration and the profile of a given duration ---

namespace detail {

// Brent's method (R. P. Brent, Algorithms for Minimization without Derivatives, 1973, ch. 4:
// inverse quadratic interpolation, secant, bisection) for a root of f on [lo, hi] with
// f(lo) < 0 <= f(hi). Returns a point within x_tolerance of the root on the f >= 0 side.
template <typename F>
double brent_root(F&& f, double lo, double f_lo, double hi, double f_hi, double x_tolerance) {
  double a = lo, fa = f_lo, b = hi, fb = f_hi;
  double c = a, fc = fa;
  double d = b - a, e = d;
  for (int iteration = 0; iteration < 200; ++iteration) {
    if ((fb > 0.0) == (fc > 0.0) && fb != 0.0 && fc != 0.0) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * x_tolerance;
    const double m = 0.5 * (c - b);
    if (std::abs(m) <= tol || fb == 0.0) break;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      const double s = fb / fa;
      double p, q;
      if (a == c) {
        p = 2.0 * m * s;
        q = 1.0 - s;
      } else {
        const double qa = fa / fc;
        const double r = fb / fc;
        p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
        q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0.0) {
        q = -q;
      } else {
        p = -p;
      }
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = d;
      }
    } else {
      d = m;
      e = d;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : std::copysign(tol, m);
    fb = f(b);
  }
  return fb >= 0.0 ? b : c;
}

}  // namespace detail

// The shortest duration of a motion from (0, v0, a0), a start that can stay inside the limits,
// to (d, vf, 0). With vf = 0 it is exact (a monotone root). With vf != 0 some durations past
// the shortest can be infeasible (a joint that must arrive moving cannot wait at the target):
// the first reachable one is searched from the velocity change's own duration in geometrically
// growing steps; it is the shortest unless the reachable interval first touches the target
// and leaves it again within one step (not seen in 10^5 random problems, but not excluded).
// False only on a numerical failure.
inline bool shortest_duration(double v0, double a0, double d, double vf, const AxisLimits& l, double& T_out);

// Whether (d, vf, 0) can be reached from (0, v0, a0) in exactly T.
inline bool reachable_in(double v0, double a0, double d, double vf, double T, const AxisLimits& l) {
  const Phases<3> change = velocity_change(v0, a0, vf, l);
  const double T_v = change.duration();
  if (T < T_v * (1.0 - 1e-12)) return false;
  Extremal far, near;
  if (!farthest(v0, a0, vf, std::max(T, T_v), l, far) || !nearest(v0, a0, vf, std::max(T, T_v), l, near)) return false;
  const double slack = 1e-12 * std::max(1.0, std::abs(d));
  return near.p_end <= d + slack && far.p_end >= d - slack;
}

namespace detail {

// vf = 0, the target at or beyond where the direct velocity change ends (d >= P_v; the caller
// mirrors the other side): the first T at which the farthest profile reaches d.
inline bool shortest_duration_forward(double v0, double a0, double d, const AxisLimits& l, double T_v, double p_v,
                                      double& T_out) {
  const auto f = [&](double T) {
    Extremal e;
    return farthest(v0, a0, 0.0, T, l, e) ? e.p_end - d : std::numeric_limits<double>::quiet_NaN();
  };
  const double slack = 1e-13 * std::max(1.0, std::abs(d));
  // Closed forms first: with a cruise the end position is linear in the cruise time; with both
  // holds and no cruise it is quadratic in the sum of the holds (coefficient a_max / 4), whose
  // linear and constant terms two evaluations of the phases give. A candidate counts only if
  // the farthest profile at that duration is the one that reaches d (it then is the root: the
  // farthest position never decreases with T).
  const auto accept = [&](double T) {
    if (!(T >= T_v) || !std::isfinite(T)) return false;
    for (int attempt = 0; attempt < 4; ++attempt) {
      const double r = f(T);
      if (std::isnan(r) || std::abs(r) > 1e-9 * std::max(1.0, std::abs(d))) return false;
      if (r >= -slack) {
        T_out = T;
        return true;
      }
      T += 8.0 * std::numeric_limits<double>::epsilon() * T;
    }
    return false;
  };
  {
    const Phases<3> up = velocity_change(v0, a0, l.v_max, l);
    const Phases<3> down = velocity_change(l.v_max, 0.0, 0.0, l);
    const AxisState s = down.run(up.run({0.0, v0, a0}));
    if (s.p <= d && accept(up.duration() + down.duration() + (d - s.p) / l.v_max)) return true;
  }
  {
    const double J = l.j_max;
    const double A = l.a_max;
    const double D = (-v0 + a0 * a0 / (2.0 * J)) / A;
    const double base = (4.0 * A - a0) / J;
    const auto end_position = [&](double W) {
      SevenPhases ph;
      ph.push((A - a0) / J, J);
      ph.push(0.5 * (W + D), 0.0);
      ph.push(2.0 * A / J, -J);
      ph.push(0.5 * (W - D), 0.0);
      ph.push(A / J, J);
      return ph.run({0.0, v0, a0}).p;
    };
    const double qa = 0.25 * A;
    const double qc = end_position(0.0) - d;
    const double qb = end_position(1.0) - d - qc - qa;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc >= 0.0) {
      const double W = (-qb + std::sqrt(disc)) / (2.0 * qa);
      if (W >= std::abs(D) && accept(W + base)) return true;
    }
  }
  // Brent on [T_v, T_hi], T_hi from stopping and then moving rest to rest: feasible, so the
  // farthest profile at T_hi reaches at least d.
  const double f_lo = p_v - d;  // at T_v the only motion is the velocity change itself
  if (f_lo >= -slack) {
    T_out = T_v;
    return true;
  }
  const Phases<3> stop = velocity_change(v0, a0, 0.0, l);
  const double p_stop = stop.run({0.0, v0, a0}).p;
  double hi = (stop.duration() + rest_to_rest_duration(d - p_stop, l)) * (1.0 + 1e-9) + 1e-12;
  double f_hi = f(hi);
  for (int doubling = 0; doubling < 60 && !(f_hi >= 0.0); ++doubling) {
    hi *= 2.0;
    f_hi = f(hi);
  }
  if (!(f_hi >= 0.0)) return false;
  T_out = brent_root(f, T_v, f_lo, hi, f_hi, 1e-15 * hi);
  return std::isfinite(T_out);
}

// A duration from which on every longer one is feasible: stop, move rest to rest to where the
// change to vf must begin, wait there as long as needed, change to vf.
inline double always_reachable_after(double v0, double a0, double d, double vf, const AxisLimits& l) {
  const Phases<3> stop = velocity_change(v0, a0, 0.0, l);
  const Phases<3> go = velocity_change(0.0, 0.0, vf, l);
  const double p_stop = stop.run({0.0, v0, a0}).p;
  const double p_go = go.run({0.0, 0.0, 0.0}).p;
  return (stop.duration() + rest_to_rest_duration(d - p_go - p_stop, l) + go.duration()) * (1.0 + 1e-9) + 1e-12;
}

}  // namespace detail

// How far inside the reachable interval d lies at duration T: min(P_max(T) - d, d - P_min(T)),
// >= 0 exactly when d is reachable in T; continuous in T (NaN on a numerical failure).
inline double reach_margin(double v0, double a0, double d, double vf, double T, const AxisLimits& l) {
  Extremal far, near;
  if (!farthest(v0, a0, vf, T, l, far) || !nearest(v0, a0, vf, T, l, near)) return std::numeric_limits<double>::quiet_NaN();
  return std::min(far.p_end - d, d - near.p_end);
}

namespace detail {

// The first T >= from with g(T) >= 0, g continuous: steps growing geometrically from `from`
// up to hi (where g >= 0), then Brent's method on the step where g turns non-negative.
template <typename G>
bool first_non_negative(G&& g, double from, double hi, double& T_out) {
  const double g_from = g(from);
  if (std::isnan(g_from)) return false;
  if (g_from >= 0.0) {
    T_out = from;
    return true;
  }
  double lo = from, g_lo = g_from;
  for (int k = 0; k <= 48; ++k) {
    const double T = k == 48 ? hi : std::min(hi, from + (hi - from) * std::ldexp(1.0, k - 48));
    const double g_T = g(T);
    if (std::isnan(g_T)) return false;
    if (g_T >= 0.0) {
      T_out = brent_root(g, lo, g_lo, T, g_T, 1e-15 * T);
      return std::isfinite(T_out);
    }
    lo = T;
    g_lo = g_T;
    if (T >= hi) break;
  }
  return false;
}

}  // namespace detail

// The first duration >= from at which (d, vf, 0) is reachable: for vf != 0, where reachable
// durations can have gaps (see shortest_duration), the end of the gap `from` lies in.
inline bool first_reachable_from(double v0, double a0, double d, double vf, const AxisLimits& l, double from,
                                 double& T_out) {
  from = std::max(from, velocity_change(v0, a0, vf, l).duration());
  const double slack = 1e-13 * std::max(1.0, std::abs(d));
  const double hi = std::max(detail::always_reachable_after(v0, a0, d, vf, l), from);
  return detail::first_non_negative([&](double T) { return reach_margin(v0, a0, d, vf, T, l) + slack; }, from, hi, T_out);
}

inline bool shortest_duration(double v0, double a0, double d, double vf, const AxisLimits& l, double& T_out) {
  const Phases<3> change = velocity_change(v0, a0, vf, l);
  const double T_v = change.duration();
  const double p_v = change.run({0.0, v0, a0}).p;
  if (vf != 0.0) {
    // The reachable interval starts as the point p_v at T_v; d enters it when the side facing
    // d reaches it (at which point the other side is behind d: feasible).
    const double slack = 1e-13 * std::max(1.0, std::abs(d));
    const double hi = std::max(detail::always_reachable_after(v0, a0, d, vf, l), T_v);
    const bool ahead = d >= p_v;
    const auto side = [&](double T) {
      Extremal e;
      if (ahead) return farthest(v0, a0, vf, T, l, e) ? e.p_end - d + slack : std::numeric_limits<double>::quiet_NaN();
      return nearest(v0, a0, vf, T, l, e) ? d - e.p_end + slack : std::numeric_limits<double>::quiet_NaN();
    };
    if (!detail::first_non_negative(side, T_v, hi, T_out)) return false;
    return reachable_in(v0, a0, d, vf, T_out, l) || first_reachable_from(v0, a0, d, vf, l, T_out, T_out);
  }
  if (d >= p_v) return detail::shortest_duration_forward(v0, a0, d, l, T_v, p_v, T_out);
  return detail::shortest_duration_forward(-v0, -a0, -d, l, T_v, -p_v, T_out);
}

// The profile of duration T (reachable: see reachable_in) from (p0, v0, a0) to (p0 + d, vf, 0),
// as constant-jerk segments starting at time t_start, appended to out[count...] (capacity
// kBlendSegments free entries needed). The blend of the farthest and the nearest profile whose
// end position is d: at the shortest duration one of the two itself.
inline constexpr int kBlendSegments = 13;

inline bool profile_of_duration(const AxisState& start, double d, double vf, double T, const AxisLimits& l,
                                double t_start, JerkSegment* out, int& count) {
  Extremal far, near;
  if (!farthest(start.v, start.a, vf, T, l, far) || !nearest(start.v, start.a, vf, T, l, near)) return false;
  const double span = far.p_end - near.p_end;
  double lambda = span > 0.0 ? (d - near.p_end) / span : 1.0;
  lambda = std::clamp(lambda, 0.0, 1.0);
  // A weight within rounding of 0 or 1 keeps the single profile (fewer segments, exact jerks).
  if (lambda > 1.0 - 1e-12) lambda = 1.0;
  if (lambda < 1e-12) lambda = 0.0;

  // Phase end times of both profiles; the one with weight 0 contributes no breakpoints.
  std::array<double, 7> end_far{}, end_near{};
  double sum_far = 0.0, sum_near = 0.0;
  for (size_t i = 0; i < 7; ++i) {
    sum_far += far.phases.t[i];
    sum_near += near.phases.t[i];
    end_far[i] = lambda == 0.0 ? T : std::min(sum_far, T);
    end_near[i] = lambda == 1.0 ? T : std::min(sum_near, T);
  }
  const double tie = std::max(1e-15, 4.0 * std::numeric_limits<double>::epsilon()) * std::max(T, 1e-3);
  AxisState s = start;
  double t = 0.0;
  size_t i = 0, k = 0;
  while (true) {
    while (i < 7 && end_far[i] <= t + tie) ++i;
    while (k < 7 && end_near[k] <= t + tie) ++k;
    if (t >= T - tie) break;
    const double next = std::min({i < 7 ? end_far[i] : T, k < 7 ? end_near[k] : T, T});
    const double jerk = (i < 7 ? lambda * far.phases.j[i] : 0.0) + (k < 7 ? (1.0 - lambda) * near.phases.j[k] : 0.0);
    out[count++] = {t_start + t, s.p, s.v, s.a, jerk};
    s = advance(s, jerk, next - t);
    t = next;
  }
  return true;
}

}  // namespace helix::otg
