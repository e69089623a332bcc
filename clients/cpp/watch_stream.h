// Following a job's Watch stream to its end: the state and progress go to a ProgressBar on
// stderr, the last job state and the result into a JobOutcome. Shared by submit --watch and
// watch.
#pragma once

#include <grpcpp/support/status.h>

#include <string>

#include "job_outcome.h"
#include "kerf/v1/service.grpc.pb.h"

namespace kerf::client {

// OK with a finished outcome, or the stream's error. When the stream ends without the final
// state or result (a server closing the stream early), GetResult fills them in; a job still
// unfinished then is ABORTED ("watch again to re-attach").
grpc::Status follow_job(kerf::v1::JobService::Stub& stub, const std::string& job_id,
                        JobOutcome& outcome);

}  // namespace kerf::client
