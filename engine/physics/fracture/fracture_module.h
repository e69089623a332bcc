// Indentation fracture in the step loop (docs/model.md section 4): after every step, the
// elastic normal forces of every grain on the surface pieces it touches feed that grain's event
// rule (grain_event_rule.h); when it fires, the fragment of that force is cut out of the
// surface pieces, which the world then holds in their new shapes (spare, inactive slots take
// the extra pieces). Every removal is logged. EventScope::kContact keeps model 2's rule: one
// FractureEventRule per grain-surface contact, begun anew when its piece is reshaped.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "physics/fracture/event_rule.h"
#include "physics/fracture/fragment.h"
#include "physics/fracture/grain_event_rule.h"
#include "physics/fracture/indentation.h"
#include "physics/fracture/surface_cut.h"
#include "world/force_module.h"
#include "world/periodic_window.h"

namespace kerf {

struct RemovalEvent {
  double time = 0.0;          // s
  double x = 0.0;             // m, contact point
  double normal_force = 0.0;  // N, the peak that fired
  double lateral_length = 0.0;  // lc, m
  double lateral_depth = 0.0;   // hc, m
  double median_depth = 0.0;    // hc_m, m (subsurface damage, not removed)
  double removed_area = 0.0;    // m^2
  int grain = 0;
};

// Which normal force of a grain-surface contact the event rule follows and sizes the fragment
// by (docs/model.md section 4.1).
enum class EventForce {
  kElastic,  // the elastic (or yield) force alone: the dashpot does not load the silicon (default)
  kTotal,    // the contact law's normal force, elastic plus damping, clamped at 0 (model 2)
};

// Whose event rule a contact feeds (docs/model.md section 4.2).
enum class EventScope {
  kGrain,    // the grain's, summed over the pieces it touches; survives reshaping (default)
  kContact,  // each grain-surface contact its own, begun anew when its piece is reshaped (model 2)
};

struct FractureSettings {
  IndentationParameters indentation;
  EventRuleParameters events;  // F_crit and h for both scopes; refire for kContact only
  EventScope scope = EventScope::kGrain;
  EventForce event_force = EventForce::kElastic;
  FragmentParameters fragment;
  SurfaceCutParameters cut;
};

class FractureModule : public StepObserver {
 public:
  // Surface pieces live in the world's fixed bodies [first_slot, first_slot + slots); grains
  // are the free bodies.
  FractureModule(FractureSettings settings, int first_slot, int slots, PeriodicWindow window);

  std::string_view name() const override { return "fracture"; }
  void after_step(World& world) override;
  // The state as numbers (fracture_module_state.cpp): the log, the episodes and the grains'
  // memories, each checked against the world on restore.
  std::vector<double> save_state() const override;
  void check_state(std::span<const double> state, const World& world) const override;
  void restore_state(std::span<const double> state, const World& world) override;

  const std::vector<RemovalEvent>& events() const { return events_; }
  double removed_area() const { return removed_area_; }
  // The largest normal force any grain-surface contact has reached: how far below F_crit a
  // run that removes nothing stays.
  double peak_normal_force() const { return peak_normal_force_; }

 private:
  struct Episode {
    FractureEventRule rule;
    Vec2 peak_point;
    Vec2 peak_normal;
    int64_t seen_at = 0;  // the step it was last in contact
  };
  // A saved state read back and checked, not yet in place.
  struct SavedState {
    double removed_area = 0.0;
    double peak_normal_force = 0.0;
    std::vector<RemovalEvent> events;
    std::map<std::pair<int, int>, Episode> episodes;
    std::vector<std::pair<size_t, GrainEventRule::Memory>> grain_memories;
  };
  SavedState read_state(std::span<const double> state, const World& world) const;
  struct Pending {
    int grain;
    double force;
    Vec2 point;
    Vec2 normal;
  };
  bool is_slot(int i) const { return i >= first_slot_ && i < first_slot_ + slots_; }
  void feed_contact_rules(World& world);
  void feed_grain_rules(World& world);
  void remove_fragment(World& world, const Pending& p);

  FractureSettings settings_;
  int first_slot_;
  int slots_;
  PeriodicWindow window_;
  std::map<std::pair<int, int>, Episode> episodes_;  // (surface slot, grain): EventScope::kContact
  // EventScope::kGrain: the grains (free bodies) and each one's rule and load this step, by
  // its slot k (grains_[k] is its body, grain_slot_[body] is k, -1 for other bodies).
  std::vector<int> grains_;
  std::vector<int> grain_slot_;
  std::vector<GrainEventRule> grain_rules_;
  std::vector<GrainLoad> loads_;
  std::vector<std::pair<size_t, GrainEventRule::Memory>> pending_grain_memories_;  // restored, not yet placed
  std::vector<Pending> pending_;
  std::vector<RemovalEvent> events_;
  double removed_area_ = 0.0;
  double peak_normal_force_ = 0.0;
};

}  // namespace kerf
