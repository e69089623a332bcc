// When a grain breaks the surface (docs/model.md section 4.2): one indentation, one grain.
//
// The load is the grain's: the sum of its elastic normal forces on every surface piece it
// touches (a convex decomposition can split one indentation between pieces), applied at their
// force-weighted mean point. Its memory belongs to the grain and survives the reshaping of the
// pieces. Fed the load every step, the rule
//   - opens an episode when the load rises above F_crit, and follows its running peak P;
//   - fires when the load falls below (1 - h) P: the peak has passed (a lateral crack grows on
//     unloading); the event reports P and the point and normal of the step that reached it;
//   - is then spent: it fires again only after the load has fallen below F_crit, by the same
//     fraction h (a new indentation can begin), or once the grain has slid one fragment length (the span of
//     the last fragment along the surface: 2 lc by default) from the last event point while
//     still loaded above F_crit. A sliding grain then chips at once, at its load there: on
//     fresh surface, loaded above the threshold, it indents anew (a sliding indenter chips
//     once per fragment length).
// So a slow ramp of the load through F_crit fires exactly once, and a grain dragged at a
// constant load above F_crit chips at a spacing of one fragment length. A grain that leaves
// the surface (load 0) during an episode fires its pending peak.
// Why h: on a noisy plateau above F_crit every dip after a slightly higher sample would be a
// new "peak"; a fall of a fraction h is needed to confirm one (it fires ~5 steps after a smooth
// peak sampled with 100 steps per contact for h = 0.01). Once spent, noise cannot fire again,
// nor re-arm it: the load must fall h below F_crit, and rise above it.
#pragma once

#include <cmath>
#include <optional>

#include "kerf/geometry/vec2.h"

namespace kerf {

struct GrainEventParameters {
  double critical_force = 0.03;  // F_crit, N
  double hysteresis = 0.01;      // h: the fall below the running peak that fires it
};

// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate_grain_event_parameters(const GrainEventParameters& p);

// The grain's load in one step.
struct GrainLoad {
  double force = 0.0;  // N, >= 0: the sum of its elastic normal forces on the surface
  Vec2 point;          // world frame, m: where it acts (force-weighted mean contact point)
  Vec2 normal;         // unit, out of the surface (force-weighted mean normal)
};

struct GrainEvent {
  double force = 0.0;  // N: the peak that fired (or the load, for a sliding grain re-armed)
  Vec2 point;
  Vec2 normal;
  bool after_slide = false;  // fired on re-arming by sliding, not at a peak
};

class GrainEventRule {
 public:
  // Everything the rule remembers, for checkpoints.
  struct Memory {
    bool in_episode = false;
    bool spent = false;
    double peak = 0.0;          // N, running peak of the episode
    Vec2 peak_point, peak_normal;
    Vec2 event_point;           // where the last event was
    Vec2 event_tangent;         // the surface's direction there
    double rearm_distance = 0.0;  // m: the last fragment's span along the surface
  };

  GrainEventRule() = default;
  explicit GrainEventRule(const GrainEventParameters& p);

  // One step. `fragment_span(force)` gives the span along the surface of the fragment an
  // event of that force cuts (2 lc, or lc). `slide(from, to)` is the displacement from one
  // point to another along the surface (the periodic window's minimum image).
  template <class Span, class Slide>
  std::optional<GrainEvent> update(const GrainLoad& load, Span&& fragment_span, Slide&& slide) {
    Memory& m = memory_;
    if (m.spent) {
      if (load.force < (1.0 - parameters_.hysteresis) * parameters_.critical_force) {
        m.spent = false;  // unloaded: a new indentation may begin
      } else if (load.force > parameters_.critical_force &&
                 std::abs(dot(slide(m.event_point, load.point), m.event_tangent)) >= m.rearm_distance) {
        return fire({load.force, load.point, load.normal, true}, fragment_span(load.force));
      } else {
        return std::nullopt;  // still in the last indentation (or within h of F_crit)
      }
    }
    if (!m.in_episode) {
      if (load.force > parameters_.critical_force) {
        m.in_episode = true;
        m.peak = load.force;
        m.peak_point = load.point;
        m.peak_normal = load.normal;
      }
      return std::nullopt;
    }
    if (load.force > m.peak) {
      m.peak = load.force;
      m.peak_point = load.point;
      m.peak_normal = load.normal;
      return std::nullopt;
    }
    if (load.force < (1.0 - parameters_.hysteresis) * m.peak) {
      return fire({m.peak, m.peak_point, m.peak_normal, false}, fragment_span(m.peak));
    }
    return std::nullopt;
  }

  bool spent() const { return memory_.spent; }
  bool in_episode() const { return memory_.in_episode; }
  // Nothing to remember: a grain far from the surface costs no state in checkpoints.
  bool idle() const { return !memory_.in_episode && !memory_.spent; }
  const Memory& memory() const { return memory_; }
  void restore(const Memory& m) { memory_ = m; }

 private:
  std::optional<GrainEvent> fire(const GrainEvent& e, double span) {
    memory_.in_episode = false;
    memory_.spent = true;
    memory_.peak = 0.0;
    memory_.event_point = e.point;
    memory_.event_tangent = {e.normal.y, -e.normal.x};
    memory_.rearm_distance = span;
    return e;
  }

  GrainEventParameters parameters_;
  Memory memory_;
};

}  // namespace kerf
