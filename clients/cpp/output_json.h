// The --json output of every verb: one JSON value on stdout, then a newline. The job object
// of submit --watch, watch and result is the public contract:
//   {"job_id", "hash", "cached", "state", "error": null|string, "result": object|null}
// where "result" is RunResult.json verbatim (what kerf-sim run --json prints).
#pragma once

#include <string>

#include "job_outcome.h"
#include "kerf/v1/service.pb.h"
#include "json_writer.h"

namespace kerf::client {

// submit without --watch: {"job_id", "hash", "cached"}.
std::string submitted_json(const kerf::v1::Job& job);

// submit --watch, watch, result.
std::string outcome_json(const JobOutcome& outcome);

// A result as JSON: RunResult.json as the server stored it; when that is empty (a server
// that did not fill it), the typed fields, so that the contract's keys are still there.
void write_run_result(JsonWriter& w, const kerf::v1::RunResult& result);

// list --json: an array of jobs (without their scenes, which Get gives).
std::string jobs_json(const kerf::v1::ListResponse& response);

// query --json: an array of rows, each with the query columns plus "scene" (protobuf's JSON
// of the resolved scene, proto field names) and "result".
std::string query_json(const kerf::v1::QueryResultsResponse& response);

}  // namespace kerf::client
