// Test systems with closed-form solutions, and a driver that steps them through the
// predict / forces / correct cycle of integrator.h exactly as a world would.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "integrate/gear5.h"
#include "integrate/integrator.h"

namespace kerf::testing {

constexpr double kPi = std::numbers::pi;

// x'' = -omega^2 x - 2 zeta omega x' + g, under-damped (0 <= zeta < 1). The closed forms
// below are for g = 0 and omega > 0; omega = 0 gives free fall (g != 0) or a prescribed
// motion at constant velocity (g = 0).
struct Oscillator {
  double omega = 2.0 * kPi;  // natural angular frequency, 1/s
  double zeta = 0.0;         // damping ratio
  double x0 = 1.0;
  double v0 = 0.0;
  double g = 0.0;            // constant acceleration

  double acceleration(double x, double v) const {
    return -omega * omega * x - 2.0 * zeta * omega * v + g;
  }
  // d^k x / dt^k at t = 0 for k = 0..5, from the equation itself:
  // x^(k) = -omega^2 x^(k-2) - 2 zeta omega x^(k-1) for k >= 3 (and + g for k = 2).
  std::array<double, 6> initial_derivatives() const {
    std::array<double, 6> d{x0, v0, acceleration(x0, v0), 0.0, 0.0, 0.0};
    for (size_t k = 3; k < d.size(); ++k) {
      d[k] = -omega * omega * d[k - 2] - 2.0 * zeta * omega * d[k - 1];
    }
    return d;
  }
  double damped_omega() const { return omega * std::sqrt(1.0 - zeta * zeta); }

  // x(t) = exp(-zeta omega t) (A cos(wd t) + B sin(wd t)), A = x0, B = (v0 + zeta omega x0)/wd.
  double position(double t) const {
    const double wd = damped_omega();
    const double b = (v0 + zeta * omega * x0) / wd;
    return std::exp(-zeta * omega * t) * (x0 * std::cos(wd * t) + b * std::sin(wd * t));
  }
  double velocity(double t) const {
    const double wd = damped_omega();
    const double b = (v0 + zeta * omega * x0) / wd;
    const double s = zeta * omega;
    return std::exp(-s * t) * ((wd * b - s * x0) * std::cos(wd * t) -
                               (wd * x0 + s * b) * std::sin(wd * t));
  }
};

// Independent degrees of freedom, each with its own oscillator (or a constant acceleration).
struct System {
  std::vector<Oscillator> oscillators;
  std::vector<double> q, v, a;

  explicit System(std::vector<Oscillator> dofs) : oscillators(std::move(dofs)) {
    for (const Oscillator& o : oscillators) {
      q.push_back(o.x0);
      v.push_back(o.v0);
    }
    a.resize(q.size());
    update_accelerations();
  }
  size_t size() const { return q.size(); }
  void update_accelerations() {
    for (size_t i = 0; i < size(); ++i) a[i] = oscillators[i].acceleration(q[i], v[i]);
  }
};

// One step of the cycle in integrator.h: predict, forces at the predicted state, correct.
inline void step(Integrator& integrator, System& s, double dt) {
  integrator.predict(dt, s.q, s.v);
  s.update_accelerations();
  integrator.correct(dt, s.a, s.q, s.v);
}

inline void run(Integrator& integrator, System& s, double dt, long steps) {
  for (long n = 0; n < steps; ++n) step(integrator, s, dt);
}

// The state error of one oscillator at time t, position and velocity in one measure (so that a
// zero crossing of either error cannot fake a small value): sqrt(dx^2 + (dv/omega)^2).
inline double state_error(const Oscillator& o, double x, double v, double t) {
  const double dx = x - o.position(t);
  const double dv = (v - o.velocity(t)) / o.omega;
  return std::sqrt(dx * dx + dv * dv);
}

// How the integrator is started: prime() (what a world does), or, for Gear, the consistent
// start with the exact third to fifth derivatives (Gear5Integrator::prime_with_higher_derivatives).
enum class Start { kPrime, kConsistent };

inline void start(Integrator& integrator, const System& s, Start how) {
  if (how == Start::kPrime || integrator.kind() != IntegratorKind::kGear5) {
    integrator.prime(s.q, s.v, s.a);
    return;
  }
  std::vector<double> d3, d4, d5;
  for (const Oscillator& o : s.oscillators) {
    const auto d = o.initial_derivatives();
    d3.push_back(d[3]);
    d4.push_back(d[4]);
    d5.push_back(d[5]);
  }
  static_cast<Gear5Integrator&>(integrator).prime_with_higher_derivatives(s.a, d3, d4, d5);
}

// Global error after integrating one oscillator from 0 to t_end with steps of t_end/steps.
inline double global_error(IntegratorKind kind, const Oscillator& o, double t_end, long steps,
                           Start how = Start::kPrime) {
  System s({o});
  auto integrator = make_integrator(kind, 1);
  start(*integrator, s, how);
  const double dt = t_end / static_cast<double>(steps);
  run(*integrator, s, dt, steps);
  return state_error(o, s.q[0], s.v[0], t_end);
}

// The observed order p of e(dt) ~ dt^p from steps and 2*steps.
inline double observed_order(IntegratorKind kind, const Oscillator& o, double t_end, long steps,
                             Start how = Start::kPrime) {
  return std::log2(global_error(kind, o, t_end, steps, how) /
                   global_error(kind, o, t_end, 2 * steps, how));
}

}  // namespace kerf::testing
