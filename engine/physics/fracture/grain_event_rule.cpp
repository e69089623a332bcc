#include "physics/fracture/grain_event_rule.h"

#include <cmath>
#include <stdexcept>

#include "kerf/util/format.h"

namespace kerf {

void validate_grain_event_parameters(const GrainEventParameters& p) {
  if (!(std::isfinite(p.critical_force) && p.critical_force >= 0.0)) {
    throw std::invalid_argument("grain event rule: critical_force = " + format_number(p.critical_force) +
                                " N is out of range; allowed [0, inf) N");
  }
  if (!(std::isfinite(p.hysteresis) && p.hysteresis >= 0.0 && p.hysteresis < 1.0)) {
    throw std::invalid_argument("grain event rule: hysteresis = " + format_number(p.hysteresis) +
                                " is out of range; allowed [0, 1)");
  }
}

GrainEventRule::GrainEventRule(const GrainEventParameters& p) : parameters_(p) {
  validate_grain_event_parameters(parameters_);
}

}  // namespace kerf
