#include "contact/restitution.h"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

#include "kerf/util/format.h"

namespace kerf {

namespace {

// The largest damping ratio searched: just under critical damping.
constexpr double kLargestDampingRatio = 0.999;

double solve_damping_ratio(double e, double n, bool clamp);

// Steps per x_max of the undamped contact: the restitution comes back to ~1e-7 of what 4x as
// many give (the force's square-root stiffness at x = 0 for n = 2 keeps the error above
// RK4's h^4).
constexpr int kStepsPerDepth = 1000;

struct State {
  double x, v;
};

double force(double x, double v, double zeta, double n, bool clamp) {
  // In contact from first touch (x = 0 while approaching) until the bodies are apart again.
  if (x < 0.0 || (x == 0.0 && v <= 0.0)) return 0.0;
  // The two shapes the contact law meets, flat (n = 1) and corner (n = 2), without pow.
  double elastic, stiffness;
  if (n == 1.0) {
    elastic = x;
    stiffness = 1.0;
  } else if (n == 2.0) {
    elastic = x * x;
    stiffness = 2.0 * x;
  } else {
    elastic = std::pow(x, n);
    stiffness = n * std::pow(x, n - 1.0);
  }
  const double f = elastic + 2.0 * zeta * std::sqrt(stiffness) * v;
  return clamp && f < 0.0 ? 0.0 : f;
}

}  // namespace

double power_law_restitution(double zeta, double n, bool clamp) {
  if (!(zeta >= 0.0 && zeta < 1.0)) {
    throw std::invalid_argument("damping ratio = " + format_number(zeta) + " is out of range; allowed [0, 1)");
  }
  if (!(n >= 1.0 && n <= 2.0)) {
    throw std::invalid_argument("force exponent = " + format_number(n) + " is out of range; allowed [1, 2]");
  }
  // The undamped depth (energy 1/2 = x^(n+1) / (n+1)) sets the step.
  const double x_max = std::pow(0.5 * (n + 1.0), 1.0 / (n + 1.0));
  const double h = x_max / kStepsPerDepth;
  State s{0.0, 1.0};
  auto accel = [&](const State& q) { return -force(q.x, q.v, zeta, n, clamp); };
  auto rk4 = [&](const State& q, double dt) {
    const State k1{q.v, accel(q)};
    const State q2{q.x + 0.5 * dt * k1.x, q.v + 0.5 * dt * k1.v};
    const State k2{q2.v, accel(q2)};
    const State q3{q.x + 0.5 * dt * k2.x, q.v + 0.5 * dt * k2.v};
    const State k3{q3.v, accel(q3)};
    const State q4{q.x + dt * k3.x, q.v + dt * k3.v};
    const State k4{q4.v, accel(q4)};
    return State{q.x + dt * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x) / 6.0,
                 q.v + dt * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v) / 6.0};
  };
  // The contact lasts about 2 x_max; heavy damping stops it sooner. Bounded for safety.
  for (int k = 0; k < 100 * kStepsPerDepth; ++k) {
    State next = rk4(s, h);
    if (next.x <= 0.0 && k > 0) {
      // The bodies part within this step. A step past the surface would integrate a force
      // that is not there, so the crossing is approached by steps halved until they fall
      // short of it, to ~1e-14 of x_max; the speed there is the rebound.
      double dt = h;
      while (dt > 1e-14 * h) {
        next = rk4(s, dt);
        if (next.x > 0.0) {
          s = next;
        } else {
          dt *= 0.5;
        }
      }
      return -s.v;
    }
    // A clamped contact whose force has vanished is in free flight: it leaves at this speed.
    if (clamp && next.v < 0.0 && force(next.x, next.v, zeta, n, clamp) == 0.0) return -next.v;
    s = next;
  }
  return 0.0;  // stuck: over-damped
}

double damping_ratio_for_power_law(double e, double n, bool clamp) {
  if (!(e > 0.0 && e <= 1.0)) {
    throw std::invalid_argument("restitution = " + format_number(e) + " is out of range; allowed (0, 1]");
  }
  if (e == 1.0) return 0.0;
  // Each world asks for the same few (a scene's restitution, two shapes): solved once each.
  static std::mutex mutex;
  static std::map<std::tuple<double, double, bool>, double> solved;
  const std::lock_guard<std::mutex> lock(mutex);
  const auto key = std::make_tuple(e, n, clamp);
  if (const auto it = solved.find(key); it != solved.end()) return it->second;
  const double zeta = solve_damping_ratio(e, n, clamp);
  solved.emplace(key, zeta);
  return zeta;
}

double lowest_reachable_restitution(double n, bool clamp) {
  return power_law_restitution(kLargestDampingRatio, n, clamp);
}

namespace {

double solve_damping_ratio(double e, double n, bool clamp) {
  // Illinois (a regula falsi that halves a stale end's weight) on r(zeta) = e(zeta) - e,
  // decreasing in zeta: r(0) = 1 - e > 0.
  double lo = 0.0, r_lo = 1.0 - e;
  double hi = kLargestDampingRatio, r_hi = power_law_restitution(hi, n, clamp) - e;
  if (r_hi > 0.0) return hi;  // below lowest_reachable_restitution: the nearest there is
  int side = 0;
  double z = lo;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    z = (lo * r_hi - hi * r_lo) / (r_hi - r_lo);
    const double r = power_law_restitution(z, n, clamp) - e;
    if (r == 0.0) return z;
    if (r > 0.0) {
      lo = z;
      r_lo = r;
      if (side == +1) r_hi *= 0.5;
      side = +1;
    } else {
      hi = z;
      r_hi = r;
      if (side == -1) r_lo *= 0.5;
      side = -1;
    }
    if (std::abs(r) < 1e-11) break;
  }
  return z;
}

}  // namespace

}  // namespace kerf
