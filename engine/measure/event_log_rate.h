// The removal rate from the fracture events themselves (docs/model.md section 7.1), with the
// error of a compound Poisson process over cascades:
//
//     rate = A / (L T),    standard error = sqrt(sum_c A_c^2) / (L T),
//
// A the area the events after the warm-up removed, L the window, T the measured time, and A_c
// the area of cascade c: a run of events of one grain, each within kCascadeGapS of its last
// (a grain still pressed above F_crit chips the fresh edge its fragment left), which are not
// independent, while separate cascades are. The staircase's batch means (removal_rate.h)
// see the same events through the surface position sampled every 16 steps, and pay for it:
// on the reference scene at 20 m/s their variance is 1.8-2.8x this one's (median over the
// runs of docs/results.md), so a target error takes that many times longer to reach.
//
// The assumptions, and what checks them: cascades arrive as a Poisson process and their areas
// are independent of one another (the coverage test, tests/unit/measure, holds the interval
// to its 95 % on such processes, and at a sequential stop); on real runs the between-run
// scatter of the rates is 0.5-0.9 of what this error predicts (chi^2 per degree of freedom on
// the studies' runs), so the interval is, if anything, too wide.
#pragma once

#include <span>

namespace kerf {

struct RemovalEvent;

// Events of one grain closer than this in time belong to one cascade (kerf.event_log's
// CASCADE_GAP_S: the two must agree).
inline constexpr double kCascadeGapS = 1e-6;

struct EventLogEstimate {
  double rate_m_per_s = 0.0;
  double standard_error_m_per_s = 0.0;
  double relative_error = 0.0;  // standard error / rate; infinite with no event
  double measured_time_s = 0.0;
  long long events = 0;
  long long cascades = 0;
  // An error is only given from this many cascades on: fewer say little about the spread.
  static constexpr long long kMinCascades = 5;
  bool has_error() const { return cascades >= kMinCascades; }
};

// From the events in [from_s, to_s] (in the order they happened), over a window of window_m.
EventLogEstimate event_log_rate(std::span<const RemovalEvent> events, double from_s, double to_s, double window_m);

}  // namespace kerf
