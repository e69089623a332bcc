// When a grain-surface contact breaks the surface (docs/model.md section 4, the event rule).
//
// A small state machine per contact episode (from the step the contact begins to the step it
// ends). Feed it the contact's normal force every step; it fires when the force starts to fall
// after a peak above F_crit, and reports that peak. Precisely, with P the running maximum of
// the force in the episode and h the hysteresis fraction:
//   - armed:  P > F_crit and P > the peak of this episode's last event (if any);
//   - fires:  at the first update, while armed, at which FN < (1 - h) P; the event reports P
//             and the step at which P was reached;
//   - re-arms: after an event only when the force exceeds the peak that fired (so a later,
//             higher peak in the same episode fires again; a lower one never does); with
//             EpisodeRefire::kNever it never re-arms, one event per episode;
//   - end:    end_contact() fires a pending armed peak (the force has fallen to zero: the
//             contact ended before the fall reached h) and then resets the episode, so that
//             the next contact starts with no memory of this one.
// With h = 0 it fires at the first step whose force is below the peak ("starts to fall"); a
// force that stays equal does not fall. Why h > 0 by default: on a noisy plateau above F_crit,
// every dip after a slightly higher sample would be a new "peak" and would fire again; a fall
// of a fraction h below the peak is needed, so noise smaller than h P cannot fire twice.
// A smooth peak sampled with N steps per contact falls by about (pi / N)^2 / 2 per step near
// its top, so with h = 0.01 and N = 100 the event fires ~5 steps after the peak it reports.
#pragma once

#include <cstdint>
#include <optional>

#include "physics/fracture/indentation.h"

namespace kerf {

inline constexpr double kDefaultEventHysteresis = 0.01;

// Whether an episode that has fired may fire again (docs/model.md section 4 leaves it open).
enum class EpisodeRefire {
  kHigherPeaks,  // a later peak above the one that fired fires again (the model's choice)
  kNever,        // one event per contact episode at most
};

struct EventRuleParameters {
  double critical_force = 0.03;                    // F_crit, N: a peak must exceed it
  double hysteresis = kDefaultEventHysteresis;     // h, 1: the fall, as a fraction of the peak, that fires
  EpisodeRefire refire = EpisodeRefire::kHigherPeaks;
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_event_rule_parameters(const EventRuleParameters& p);

// F_crit from the indentation parameters (one source for it: the surface material).
EventRuleParameters event_rule_parameters_for(const IndentationParameters& indentation,
                                              double hysteresis = kDefaultEventHysteresis,
                                              EpisodeRefire refire = EpisodeRefire::kHigherPeaks);

struct FractureEvent {
  double peak_force = 0.0;  // P, N: the force that sizes the fragment
  int64_t peak_step = 0;    // index in the episode of the update that reached P (0: the first)
  int64_t fire_step = 0;    // index of the update that fired (the episode's length if at its end)
  int ordinal = 0;          // 1 for the episode's first event, 2 for the second, ...
  bool at_contact_end = false;
};

class FractureEventRule {
 public:
  // Validates the parameters.
  explicit FractureEventRule(const EventRuleParameters& parameters = {});

  // One step of the contact, with its normal force in N (finite; throws std::invalid_argument
  // otherwise). Starts an episode if none is running.
  std::optional<FractureEvent> update(double normal_force);
  // The contact has ended: fires a pending armed peak, then resets.
  std::optional<FractureEvent> end_contact();

  // Whether the last update set a new running maximum of the episode: the caller keeps the
  // contact point and normal of that step, which are where an event at this peak happens.
  bool peak_updated() const { return peak_updated_; }
  bool in_contact() const { return in_contact_; }
  bool armed() const;
  double running_peak() const { return peak_; }    // N; 0 outside an episode
  double fired_peak() const { return fired_peak_; }  // N; the last event's peak, 0 if none
  int events() const { return events_; }             // in the current episode
  const EventRuleParameters& parameters() const { return parameters_; }

  // Everything the rule remembers of its episode, for checkpoints.
  struct Memory {
    bool in_contact = false;
    bool peak_updated = false;
    int64_t step = 0;
    double peak = 0.0;
    int64_t peak_step = 0;
    double fired_peak = 0.0;
    int events = 0;
  };
  Memory memory() const { return {in_contact_, peak_updated_, step_, peak_, peak_step_, fired_peak_, events_}; }
  void restore(const Memory& m) {
    in_contact_ = m.in_contact;
    peak_updated_ = m.peak_updated;
    step_ = m.step;
    peak_ = m.peak;
    peak_step_ = m.peak_step;
    fired_peak_ = m.fired_peak;
    events_ = m.events;
  }

 private:
  FractureEvent fire(bool at_end);

  EventRuleParameters parameters_;
  bool in_contact_ = false;
  bool peak_updated_ = false;
  int64_t step_ = 0;  // updates so far in the episode
  double peak_ = 0.0;
  int64_t peak_step_ = 0;
  double fired_peak_ = 0.0;
  int events_ = 0;
};

}  // namespace kerf
