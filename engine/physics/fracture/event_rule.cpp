#include "physics/fracture/event_rule.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"

namespace kerf {

void validate_event_rule_parameters(const EventRuleParameters& p) {
  if (!(std::isfinite(p.critical_force) && p.critical_force >= 0.0)) {
    throw std::invalid_argument("event rule parameters: critical_force = " + format_number(p.critical_force) +
                                " N is out of range; allowed [0, inf) N");
  }
  if (!(std::isfinite(p.hysteresis) && p.hysteresis >= 0.0 && p.hysteresis < 1.0)) {
    throw std::invalid_argument("event rule parameters: hysteresis = " + format_number(p.hysteresis) +
                                " is out of range; allowed [0, 1)");
  }
  if (p.refire != EpisodeRefire::kHigherPeaks && p.refire != EpisodeRefire::kNever) {
    throw std::invalid_argument("event rule parameters: refire = " + std::to_string(static_cast<int>(p.refire)) +
                                " is not known; allowed: kHigherPeaks, kNever");
  }
}

EventRuleParameters event_rule_parameters_for(const IndentationParameters& indentation, double hysteresis,
                                              EpisodeRefire refire) {
  validate_indentation_parameters(indentation);
  EventRuleParameters p{indentation.critical_force, hysteresis, refire};
  validate_event_rule_parameters(p);
  return p;
}

FractureEventRule::FractureEventRule(const EventRuleParameters& parameters) : parameters_(parameters) {
  validate_event_rule_parameters(parameters_);
}

bool FractureEventRule::armed() const {
  // fired_peak_ is 0 before the first event, and the critical force is >= 0.
  if (parameters_.refire == EpisodeRefire::kNever && events_ > 0) return false;
  return in_contact_ && peak_ > parameters_.critical_force && peak_ > fired_peak_;
}

FractureEvent FractureEventRule::fire(bool at_end) {
  fired_peak_ = peak_;
  ++events_;
  return {peak_, peak_step_, at_end ? step_ : step_ - 1, events_, at_end};
}

std::optional<FractureEvent> FractureEventRule::update(double normal_force) {
  if (!std::isfinite(normal_force)) {
    throw std::invalid_argument("FractureEventRule::update: normal_force = " + format_number(normal_force) +
                                " N is not finite");
  }
  const int64_t step = step_++;
  if (!in_contact_) {
    in_contact_ = true;
    peak_ = normal_force;
    peak_step_ = step;
    peak_updated_ = true;
    return std::nullopt;
  }
  peak_updated_ = normal_force > peak_;
  if (peak_updated_) {
    peak_ = normal_force;
    peak_step_ = step;
    return std::nullopt;  // still rising
  }
  if (armed() && normal_force < (1.0 - parameters_.hysteresis) * peak_) return fire(false);
  return std::nullopt;
}

std::optional<FractureEvent> FractureEventRule::end_contact() {
  std::optional<FractureEvent> event;
  if (armed()) event = fire(true);
  in_contact_ = false;
  peak_updated_ = false;
  step_ = 0;
  peak_ = 0.0;
  peak_step_ = 0;
  fired_peak_ = 0.0;
  events_ = 0;
  return event;
}

}  // namespace kerf
