// Stiff and extreme cases: each must either run stably (energy residual bounded, no body
// through another, nothing non-finite) or be stopped at once by the stability guard with an
// error that names the bodies, the quantity and a stable time step. `kerf-sim stress` runs
// them and prints a table; the tests assert each outcome.
#pragma once

#include <string>
#include <vector>

#include "world/world.h"

namespace kerf {

struct StressCase {
  std::string name;
  std::string what;  // one line for the table
  std::vector<BodySpec> bodies;
  WorldOptions options;
  long long steps = 0;  // how long to run
  bool expect_stop = false;  // the guard should stop it
};

struct StressOutcome {
  bool stopped = false;
  std::string quantity;  // what the guard saw, if it stopped
  std::string message;
  double stable_dt = 0.0;  // what the guard suggested
  long long steps = 0;
  double dt = 0.0;
  double relative_residual = 0.0;
  double max_overlap_fraction = 0.0;
  double wall_s = 0.0;
};

std::vector<StressCase> make_stress_cases();
StressOutcome run_stress_case(const StressCase& c);

}  // namespace kerf
