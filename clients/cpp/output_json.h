// The --json output of every verb: one JSON value on stdout, then a newline. The job object
// of submit --watch, watch and result is the public contract:
//   {"job_id", "hash", "cached", "state", "error": null|string, "result": object|null}
// where "result" is the RunResult message as kerf-sim run --json prints it
// (kerf/json/message_json.h, the one spelling of kerf's messages).
#pragma once

#include <string>

#include "job_outcome.h"
#include "kerf/v1/service.pb.h"

namespace kerf::client {

// submit without --watch: {"job_id", "hash", "cached"}.
std::string submitted_json(const kerf::v1::Job& job);

// submit --watch, watch, result.
std::string outcome_json(const JobOutcome& outcome);

// list --json: an array of jobs (without their scenes, which Get gives).
std::string jobs_json(const kerf::v1::ListResponse& response);

// query --json: an array of rows, each with the query columns plus "scene" (the resolved
// scene) and "result", as kerf-sim run --json prints them.
std::string query_json(const kerf::v1::QueryResultsResponse& response);

}  // namespace kerf::client
