#include "worker_options.h"

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "kerf/util/checked_command_line.h"

namespace kerf::worker {

namespace {

bool whole_number(const std::string& text, int low, int high, int& out) {
  int value = 0;
  if (!parse_number_text(text, value) || value < low || value > high) return false;
  out = value;
  return true;
}

bool host_port(const std::string& text) { return text.rfind(':') != std::string::npos; }

}  // namespace

int parse_worker_options(int argc, char** argv, WorkerOptions& o) {
  // KERF_SERVER, as the clients read it, is the server unless --server names another.
  if (const char* from_environment = std::getenv("KERF_SERVER"); from_environment && *from_environment) {
    if (!host_port(from_environment)) {
      std::fprintf(stderr, "kerf-worker: KERF_SERVER=%s: not a valid value; it takes HOST:PORT\n", from_environment);
      return 2;
    }
    o.server = from_environment;
  }
  const std::vector<CheckedOption> options = {
      {"--server", "HOST:PORT", "the kerf-server to pull jobs from (default $KERF_SERVER, else 127.0.0.1:50051)",
       "HOST:PORT", [&](const std::string& v) { o.server = v; return host_port(v); }},
      {"--name", "NAME", "this worker's name in the server's log and the results (default HOST/PID)",
       "a name without spaces",
       [&](const std::string& v) { o.name = v; return !v.empty() && v.find_first_of(" \t\n") == std::string::npos; }},
      {"--scratch", "DIR", "where a run's record is written before it is uploaded (default: a folder in /tmp)",
       "a folder", [&](const std::string& v) { o.scratch = v; return !v.empty(); }},
      {"--slots", "N", "jobs run at once (default 1; one per core this machine gives kerf)",
       "a whole number in [1, 256]", [&](const std::string& v) { return whole_number(v, 1, 256, o.slots); }},
      {"--token-file", "FILE",
       "this worker's token, a worker token of the server's --token-file (default $KERF_TOKEN, else the file "
       "$KERF_TOKEN_FILE)",
       "a file", [&](const std::string& v) { o.token_file = v; return !v.empty(); }},
      {"--ca", "FILE", "check a TLS server against this CA (PEM; default $KERF_CA)", "a file",
       [&](const std::string& v) { o.ca_file = v; return !v.empty(); }},
      {"--max-jobs", "N", "exit after this many jobs (default 0: until stopped)", "a whole number >= 0 (0: no limit)",
       [&](const std::string& v) { return whole_number(v, 0, 1'000'000'000, o.max_jobs); }},
  };
  CLI::App app("kerf-worker: runs a kerf-server's queued jobs on this machine and uploads their records.",
               "kerf-worker");
  app.footer("SIGTERM or SIGINT stop it: running jobs stop, their records go to the server, and the\n"
             "server queues them again.");
  app.get_formatter()->column_width(24);
  return parse_checked(app, options, argc, argv, "kerf-worker");
}

}  // namespace kerf::worker
