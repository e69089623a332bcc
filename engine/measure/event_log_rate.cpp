#include "measure/event_log_rate.h"

#include <cmath>
#include <limits>
#include <map>

#include "physics/fracture/fracture_module.h"

namespace kerf {

EventLogEstimate event_log_rate(std::span<const RemovalEvent> events, double from_s, double to_s, double window_m) {
  struct Cascade {
    double last_s;
    double area;
  };
  std::map<int, Cascade> running;  // by grain: the cascade it is in (ordered: the sums are reproducible)
  double area = 0.0, finished_squares = 0.0;
  EventLogEstimate e;
  for (const RemovalEvent& ev : events) {
    if (ev.time < from_s || ev.time > to_s) continue;
    ++e.events;
    area += ev.removed_area;
    auto [it, first] = running.try_emplace(ev.grain, Cascade{ev.time, 0.0});
    if (!first && ev.time - it->second.last_s >= kCascadeGapS) {  // the grain's last cascade ended
      finished_squares += it->second.area * it->second.area;
      it->second.area = 0.0;
      ++e.cascades;
    }
    it->second.area += ev.removed_area;
    it->second.last_s = ev.time;
  }
  double squares = finished_squares;
  for (const auto& [grain, cascade] : running) squares += cascade.area * cascade.area;
  e.cascades += static_cast<long long>(running.size());
  e.measured_time_s = std::max(to_s - from_s, 0.0);
  const double exposure = window_m * e.measured_time_s;
  if (exposure <= 0.0) return e;
  e.rate_m_per_s = area / exposure;
  e.standard_error_m_per_s = std::sqrt(squares) / exposure;
  e.relative_error = area > 0.0 ? std::sqrt(squares) / area : std::numeric_limits<double>::infinity();
  return e;
}

}  // namespace kerf
