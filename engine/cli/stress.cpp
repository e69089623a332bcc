// `kerf-sim stress [--json]`: the stiff and extreme cases of cases/stress_cases.h, each run
// to its end or until the stability guard stops it, as a table. Exit code 0 when every case
// did what it should (ran stably, or was stopped where it must be), 1 otherwise.
#include <cmath>
#include <cstdio>
#include <string>

#include "cases/stress_cases.h"
#include "cli/commands.h"
#include "util/format.h"

namespace kerf::cli {

namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  out.push_back('"');
  return out;
}

}  // namespace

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
  if (json) std::printf("[");
  else std::printf("%-22s %-9s %-8s %10s %12s %12s  %s\n", "case", "expected", "outcome", "steps",
                   "residual", "max overlap", "what / guard message");
  int k = 0;
  for (const StressCase& c : make_stress_cases()) {
    const StressOutcome o = run_stress_case(c);
    const bool as_expected = o.stopped == c.expect_stop;
    all_as_expected = all_as_expected && as_expected;
    if (json) {
      std::printf("%s\n {\"case\": %s, \"what\": %s, \"expected\": \"%s\", \"outcome\": \"%s\", \"as_expected\": %s, "
                  "\"steps\": %lld, \"dt_s\": %s, \"relative_residual\": %s, \"max_overlap_fraction\": %s, "
                  "\"quantity\": %s, \"message\": %s, \"stable_dt_s\": %s, \"wall_s\": %s}",
                  k++ ? "," : "", json_string(c.name).c_str(), json_string(c.what).c_str(),
                  c.expect_stop ? "stop" : "stable", o.stopped ? "stopped" : "stable", as_expected ? "true" : "false",
                  o.steps, format_number(o.dt).c_str(), format_number(o.relative_residual).c_str(),
                  format_number(o.max_overlap_fraction).c_str(), json_string(o.quantity).c_str(),
                  json_string(o.message).c_str(), format_number(o.stable_dt).c_str(), format_number(o.wall_s).c_str());
    } else {
      std::printf("%-22s %-9s %-8s %10lld %12.3g %12.3g  %s\n", c.name.c_str(), c.expect_stop ? "stop" : "stable",
                  o.stopped ? "stopped" : "stable", o.steps, o.relative_residual, o.max_overlap_fraction,
                  o.stopped ? o.message.c_str() : c.what.c_str());
      if (!as_expected) std::printf("%-22s ^ NOT AS EXPECTED\n", "");
    }
  }
  if (json) std::printf("\n]\n");
  return all_as_expected ? 0 : 1;
}

}  // namespace kerf::cli
