// How a job ended, as watch, result and submit --watch report it: the job (its last state)
// and, for a succeeded job, its result.
#pragma once

#include <optional>

#include "exit_codes.h"
#include "kerf/v1/service.pb.h"

namespace kerf::client {

struct JobOutcome {
  kerf::v1::Job job;
  std::optional<kerf::v1::RunResult> result;
};

// SUCCEEDED, FAILED or CANCELLED: nothing more will happen to the job.
bool is_finished(kerf::v1::JobState::Value state);

// 0 for SUCCEEDED, 1 for FAILED or CANCELLED, 6 for a job that has not finished.
ExitCode exit_code_for(const JobOutcome& outcome);

}  // namespace kerf::client
