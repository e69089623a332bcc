// `kerf-sim stress [--json]`: the stiff and extreme cases of cases/stress_cases.h, each run
// to its end or until the stability guard stops it, as a table. Exit code 0 when every case
// did what it should (ran stably, or was stopped where it must be), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <string>

#include "cases/stress_cases.h"
#include "cli/commands.h"
#include "kerf/json/json_text.h"

namespace kerf::cli {

int run_stress(int argc, char** argv) {
  bool json = false;
  for (int k = 0; k < argc; ++k) {
    if (std::string(argv[k]) == "--json") {
      json = true;
    } else {
      std::fprintf(stderr, "kerf-sim stress: unknown option '%s'\nusage: kerf-sim stress [--json]\n", argv[k]);
      return 2;
    }
  }
  bool all_as_expected = true;
  nlohmann::ordered_json report = nlohmann::ordered_json::array();
  if (!json) {
    std::printf("%-22s %-9s %-8s %10s %12s %12s  %s\n", "case", "expected", "outcome", "steps", "residual",
                "max overlap", "what / guard message");
  }
  for (const StressCase& c : make_stress_cases()) {
    const StressOutcome o = run_stress_case(c);
    const bool as_expected = o.stopped == c.expect_stop;
    all_as_expected = all_as_expected && as_expected;
    if (json) {
      report.push_back({{"case", c.name}, {"what", c.what}, {"expected", c.expect_stop ? "stop" : "stable"},
                        {"outcome", o.stopped ? "stopped" : "stable"}, {"as_expected", as_expected},
                        {"steps", o.steps}, {"dt_s", json_number(o.dt)},
                        {"relative_residual", json_number(o.relative_residual)},
                        {"max_overlap_fraction", json_number(o.max_overlap_fraction)}, {"quantity", o.quantity},
                        {"message", o.message}, {"stable_dt_s", json_number(o.stable_dt)},
                        {"wall_s", json_number(o.wall_s)}});
    } else {
      std::printf("%-22s %-9s %-8s %10lld %12.3g %12.3g  %s\n", c.name.c_str(), c.expect_stop ? "stop" : "stable",
                  o.stopped ? "stopped" : "stable", o.steps, o.relative_residual, o.max_overlap_fraction,
                  o.stopped ? o.message.c_str() : c.what.c_str());
      if (!as_expected) std::printf("%-22s ^ NOT AS EXPECTED\n", "");
    }
  }
  if (json) std::printf("%s\n", json_text(report).c_str());
  return all_as_expected ? 0 : 1;
}

}  // namespace kerf::cli
