#include "job_outcome.h"

namespace kerf::client {

bool is_finished(kerf::v1::JobState::Value state) {
  return state == kerf::v1::JobState::SUCCEEDED || state == kerf::v1::JobState::FAILED ||
         state == kerf::v1::JobState::CANCELLED;
}

ExitCode exit_code_for(const JobOutcome& outcome) {
  switch (outcome.job.state()) {
    case kerf::v1::JobState::SUCCEEDED: return kExitOk;
    case kerf::v1::JobState::FAILED:
    case kerf::v1::JobState::CANCELLED: return kExitJobFailed;
    default: return kExitNotFinished;
  }
}

}  // namespace kerf::client
