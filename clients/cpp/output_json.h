// The --json output of every verb: one JSON value on stdout, then a newline. The job object
// of submit --watch, watch and result is the public contract:
//   {"job_id", "hash", "cached", "state", "error": null|string, "result": object|null}
// where "result" is RunResult.json's object (what kerf-sim run --json prints). Written with
// nlohmann's JSON, the one JSON writer of kerf but the canonical scene text.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "job_outcome.h"
#include "kerf/v1/service.pb.h"

namespace kerf::client {

// submit without --watch: {"job_id", "hash", "cached"}.
std::string submitted_json(const kerf::v1::Job& job);

// submit --watch, watch, result.
std::string outcome_json(const JobOutcome& outcome);

// A result as JSON: RunResult.json as the server stored it; when that is empty (a server
// that did not fill it), the typed fields, so that the contract's keys are still there.
nlohmann::ordered_json run_result_json(const kerf::v1::RunResult& result);

// The compact text of a JSON value; bytes that are not UTF-8 become U+FFFD.
std::string json_text(const nlohmann::ordered_json& value);

// list --json: an array of jobs (without their scenes, which Get gives).
std::string jobs_json(const kerf::v1::ListResponse& response);

// query --json: an array of rows, each with the query columns plus "scene" (protobuf's JSON
// of the resolved scene, proto field names) and "result".
std::string query_json(const kerf::v1::QueryResultsResponse& response);

}  // namespace kerf::client
