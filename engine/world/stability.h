// The stability guard: the checks every step makes so that a run never silently produces
// garbage, and the error it stops with when one fails.
#pragma once

#include <stdexcept>
#include <string>

namespace kerf {

struct StabilityLimits {
  // Off only to measure what the guard costs (kerf-bench); every real run keeps it on.
  bool enabled = true;
  // A contact whose overlap area exceeds this fraction of the smaller body's area means the
  // step is too long for the contact's stiffness (or a body was placed inside another).
  double max_overlap_fraction = 0.2;
  // Kinetic + stored energy may not exceed this multiple of the energy put in so far.
  double max_energy_growth = 2.0;
  // Energy is checked every this many steps (it costs a pass over the bodies).
  int energy_check_interval = 64;
};

// A run stopped by the guard. The message names the bodies, the quantity that went wrong, the
// time step in use and one that would be stable.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(std::string quantity, std::string message, double time, long long step,
                  double dt, double stable_dt)
      : std::runtime_error(std::move(message)),
        quantity_(std::move(quantity)),
        time_(time),
        step_(step),
        dt_(dt),
        stable_dt_(stable_dt) {}
  const std::string& quantity() const { return quantity_; }
  double time() const { return time_; }
  long long step() const { return step_; }
  double dt() const { return dt_; }
  double stable_dt() const { return stable_dt_; }

 private:
  std::string quantity_;
  double time_;
  long long step_;
  double dt_;
  double stable_dt_;
};

}  // namespace kerf
