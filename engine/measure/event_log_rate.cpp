#include "measure/event_log_rate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/fracture/fracture_module.h"

namespace kerf {

void EventLogTally::add(const RemovalEvent& event) {
  ++events_;
  area_ += event.removed_area;
  auto [it, first] = running_.try_emplace(event.grain, Cascade{event.time, 0.0});
  if (!first && event.time - it->second.last_s >= kCascadeGapS) {  // the grain's last cascade ended
    finished_squares_ += it->second.area * it->second.area;
    ++finished_cascades_;
    it->second.area = 0.0;
  }
  it->second.area += event.removed_area;
  it->second.last_s = event.time;
}

void EventLogTally::take_new(std::span<const RemovalEvent> log, double from_s) {
  for (; seen_ < log.size(); ++seen_) {
    if (log[seen_].time >= from_s) add(log[seen_]);
  }
}

EventLogEstimate EventLogTally::estimate(double from_s, double to_s, double window_m) const {
  double squares = finished_squares_;
  for (const auto& [grain, cascade] : running_) squares += cascade.area * cascade.area;
  EventLogEstimate e;
  e.events = events_;
  e.cascades = finished_cascades_ + static_cast<long long>(running_.size());
  e.measured_time_s = std::max(to_s - from_s, 0.0);
  const double exposure = window_m * e.measured_time_s;
  if (exposure <= 0.0) return e;
  e.rate_m_per_s = area_ / exposure;
  e.standard_error_m_per_s = std::sqrt(squares) / exposure;
  e.relative_error = area_ > 0.0 ? std::sqrt(squares) / area_ : std::numeric_limits<double>::infinity();
  return e;
}

EventLogEstimate event_log_rate(std::span<const RemovalEvent> events, double from_s, double to_s, double window_m) {
  EventLogTally tally;
  for (const RemovalEvent& event : events) {
    if (event.time >= from_s && event.time <= to_s) tally.add(event);
  }
  return tally.estimate(from_s, to_s, window_m);
}

}  // namespace kerf
