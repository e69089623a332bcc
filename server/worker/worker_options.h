// The command line of kerf-worker.
#pragma once

#include <string>

namespace kerf::worker {

struct WorkerOptions {
  std::string server = "127.0.0.1:50051";
  std::string name;     // empty: HOST/PID
  std::string scratch;  // where run records are written before they are uploaded; empty: a temp folder
  int slots = 1;        // jobs run at once
  int max_jobs = 0;     // exit after this many jobs; 0: run until stopped
  std::string token_file;  // the worker token; empty: $KERF_TOKEN, else the file $KERF_TOKEN_FILE
  std::string ca_file;     // the CA of a TLS server; empty: $KERF_CA, else plain TCP
};

// Returns -1 to go on, or the exit code (0 after --help, 2 after a usage error).
int parse_worker_options(int argc, char** argv, WorkerOptions& options);

}  // namespace kerf::worker
