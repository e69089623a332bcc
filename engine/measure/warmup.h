// The start-up of a wire-saw run, left out of its rates (docs/model.md section 7.2).
//
// The wire is placed above the grains and falls onto them under its load; its first landing
// (at ~2 m/s in the reference scene) is an artefact of the placement, not of sawing. The
// detector follows the wire through three phases, fed once per step:
//   placed  -> landing:  the wire first touches a grain;
//   landing -> rebound:  the grains have stopped its fall (its vertical velocity >= 0);
//   rebound -> done:     it moves down again (v_y < 0): the top of its rebound, or, for a wire
//                        that comes to rest on the grains, the first swing of its settling.
// From then on the wire's height is the sawing process's own: it rests on the grains, or
// (at low pressure and high speed) is thrown up by tumbling grains and lands again, over and
// over; neither depends on where it was placed. The warm-up is the time it took.
// A plain value (trivially copyable): it travels in run checkpoints as bytes.
#pragma once

namespace kerf {

class WarmupDetector {
 public:
  enum class Phase : int { kPlaced = 0, kLanding = 1, kRebound = 2, kDone = 3 };

  // One step at time t: whether the wire touches a grain, and its vertical velocity (m/s,
  // > 0 away from the surface). A no-op once done.
  void update(double t, bool wire_touches_a_grain, double wire_vy) {
    switch (phase_) {
      case Phase::kPlaced:
        if (wire_touches_a_grain) phase_ = Phase::kLanding;
        break;
      case Phase::kLanding:
        if (wire_vy >= 0.0) phase_ = Phase::kRebound;
        break;
      case Phase::kRebound:
        if (wire_vy < 0.0) {
          phase_ = Phase::kDone;
          end_s_ = t;
        }
        break;
      case Phase::kDone:
        break;
    }
  }

  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::kDone; }
  double end_s() const { return end_s_; }  // valid when done()

 private:
  Phase phase_ = Phase::kPlaced;
  double end_s_ = 0.0;
};

}  // namespace kerf
