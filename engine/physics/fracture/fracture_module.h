// Indentation fracture in the step loop (physics.md section 4): after every step, the normal
// force of every grain-surface contact feeds that contact's event rule; when it fires, the
// fragment of that peak force is cut out of the surface pieces, which the world then holds in
// their new shapes (spare, inactive slots take the extra pieces). Every removal is logged.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "physics/fracture/event_rule.h"
#include "physics/fracture/fragment.h"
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
// by (physics.md does not say; a choice).
enum class EventForce {
  kTotal,    // the contact law's normal force, elastic plus damping, clamped at 0 (default)
  kElastic,  // its elastic part k_n A0 / (a_i + a_j) alone: the dashpot does not break silicon
};

struct FractureSettings {
  IndentationParameters indentation;
  EventRuleParameters events;
  EventForce event_force = EventForce::kTotal;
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
  std::vector<double> save_state() const override;
  void restore_state(std::span<const double> state) override;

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
  struct Pending {
    int grain;
    double force;
    Vec2 point;
    Vec2 normal;
  };
  bool is_slot(int i) const { return i >= first_slot_ && i < first_slot_ + slots_; }
  void remove_fragment(World& world, const Pending& p);

  FractureSettings settings_;
  int first_slot_;
  int slots_;
  PeriodicWindow window_;
  std::map<std::pair<int, int>, Episode> episodes_;  // (surface slot, grain)
  std::vector<Pending> pending_;
  std::vector<RemovalEvent> events_;
  double removed_area_ = 0.0;
  double peak_normal_force_ = 0.0;
};

}  // namespace kerf
