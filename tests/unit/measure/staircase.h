// Synthetic removal curves for the removal-rate tests: the mean surface position of a surface
// that loses material in rare, discrete events, sampled at a fixed cadence.
//
// Events form a Poisson process of rate lambda; each lowers the surface by an exponential
// amount of mean a; so y(t) = y0 - (sum of the steps up to t), a compound Poisson staircase
// with the true mean removal rate lambda * a. Uniforms from uniform_open01 (scene/unit_uniform.h)
// and exponentials by inversion, so the curves are the same with every standard library.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

#include "measure/removal_rate.h"
#include "scene/unit_uniform.h"

namespace kerf::testing {

struct Staircase {
  double event_rate_per_s = 2e6;    // lambda
  double mean_step_m = 3e-9;        // a: ~1.5 um^2 removed from a 500 um window
  double duration_s = 1e-3;         // T
  int samples = 16000;              // at t = (i + 1) T / samples
  double y0_m = 1e-4;               // a surface far from the origin, to test precision

  double true_rate() const { return event_rate_per_s * mean_step_m; }
};

inline double exponential(std::mt19937_64& rng, double mean) {
  return -mean * std::log(uniform_open01(rng));
}

// Feeds one curve to `sink(t, y)` and returns the number of events.
template <typename Sink>
int generate_staircase(const Staircase& s, std::mt19937_64& rng, Sink&& sink) {
  const double dt = s.duration_s / s.samples;
  double next_event = exponential(rng, 1.0 / s.event_rate_per_s);
  double y = s.y0_m;
  int events = 0;
  for (int i = 0; i < s.samples; ++i) {
    const double t = (i + 1) * dt;
    while (next_event <= t) {
      y -= exponential(rng, s.mean_step_m);
      next_event += exponential(rng, 1.0 / s.event_rate_per_s);
      ++events;
    }
    sink(t, y);
  }
  return events;
}

}  // namespace kerf::testing
