// One function per verb: builds the request from the parsed command line, makes the call and
// prints the answer. Each returns the process's exit code (exit_codes.h). The network part is
// kept to this layer; what is printed is made by the pure output_* functions.
#pragma once

#include "job_outcome.h"
#include "options.h"

namespace kerf::client {

int run_submit(const Command& command);
int run_watch(const Command& command);
int run_result(const Command& command);
int run_list(const Command& command);
int run_cancel(const Command& command);
int run_query(const Command& command);
int run_download(const Command& command);

// The end of a job on stdout, as text or the contract's JSON object; returns 0 for a
// succeeded job, 1 for a failed or cancelled one.
int print_outcome(const Command& command, const JobOutcome& outcome);

}  // namespace kerf::client
