// Exit codes of the kerf CLI. They are part of its contract (clients/cpp/README.md): scripts
// and the end-to-end tests branch on them, so a number never changes meaning.
#pragma once

#include <grpcpp/support/status_code_enum.h>

#include <string_view>

namespace kerf::client {

enum ExitCode : int {
  kExitOk = 0,           // the call succeeded; for a job: it SUCCEEDED
  kExitJobFailed = 1,    // the job ended FAILED or CANCELLED
  kExitUsage = 2,        // bad command line or scene file, or INVALID_ARGUMENT from the server
  kExitNotFound = 3,     // NOT_FOUND: no such job (or no artifact for it)
  kExitUnreachable = 4,  // UNAVAILABLE or DEADLINE_EXCEEDED: no server, or it did not answer
  kExitExhausted = 5,    // RESOURCE_EXHAUSTED, the queue full: the same request passes later
  kExitNotFinished = 6,  // the job is still queued or running (kerf result, kerf download)
  kExitOther = 7,        // any other error, on either side
  kExitOverLimit = 8,    // RESOURCE_EXHAUSTED, over a limit of the server: never passes as it is
  kExitNotAllowed = 9,   // UNAUTHENTICATED or PERMISSION_DENIED: no token, an unknown one, or
                         // one whose role (or owner) does not allow the request
};

// The exit code for a failed call. A deadline counts as unreachable: the client only gives up
// on a server that does not answer (the long streams carry no deadline).
ExitCode exit_code_for(grpc::StatusCode code);

// A RESOURCE_EXHAUSTED is a full queue (5) only when the server's kerf-refusal trailer says
// "queue-full"; with "over-limit", or no trailer (gRPC's own message size limit), the request
// is over a limit and retrying it does not help (8). Other codes as exit_code_for.
ExitCode exit_code_for_refusal(grpc::StatusCode code, std::string_view refusal);

// As exit_code_for, for the calls that need a finished job (GetResult, DownloadArtifact):
// there FAILED_PRECONDITION means "not finished yet".
ExitCode exit_code_for_finished_job_call(grpc::StatusCode code);

// The canonical name of a status code ("INVALID_ARGUMENT"), as gRPC's other languages print it.
std::string_view status_code_name(grpc::StatusCode code);

}  // namespace kerf::client
