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
// their variance is 2.25x this one's (the median over the 136 runs of docs/results.md), so a
// target error takes that many times longer to reach.
//
// The assumptions, and what checks them: cascades arrive as a Poisson process and their areas
// are independent of one another (the coverage test, tests/unit/measure, holds the interval
// to its 95 % on such processes, and at a sequential stop); on real runs the between-run
// scatter of the rates is 0.77 of what this error predicts (chi^2 per degree of freedom, 114
// of them, docs/model.md section 7.1), so the interval holds or is, if anything, too wide.
#pragma once

#include <cstddef>
#include <map>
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

// The sums of the estimate, kept as events come (in the order they happened), so that a run
// asks for its estimate as often as it likes at the cost of its new events only.
class EventLogTally {
 public:
  void add(const RemovalEvent& event);
  // The events of `log` not yet seen (a log only grows), those from `from_s` on.
  void take_new(std::span<const RemovalEvent> log, double from_s);
  EventLogEstimate estimate(double from_s, double to_s, double window_m) const;

 private:
  struct Cascade {
    double last_s;
    double area;
  };
  std::map<int, Cascade> running_;  // by grain: its last cascade (ordered: the sums are reproducible)
  double area_ = 0.0;
  double finished_squares_ = 0.0;
  long long events_ = 0;
  long long finished_cascades_ = 0;
  std::size_t seen_ = 0;
};

// From the events in [from_s, to_s] (in the order they happened), over a window of window_m.
EventLogEstimate event_log_rate(std::span<const RemovalEvent> events, double from_s, double to_s, double window_m);

}  // namespace kerf
