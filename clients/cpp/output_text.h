// The text output of every verb, for people: short numbers, aligned tables. Scripts use
// --json or --csv, whose spelling is exact.
#pragma once

#include <string>

#include "job_outcome.h"
#include "kerf/v1/service.pb.h"

namespace kerf::client {

// submit without --watch: the job id on the first line (for $(kerf submit ... | head -1)),
// then "cached" when the store already had the result.
std::string submitted_text(const kerf::v1::Job& job);

// The end of a job: its state line, then the main result fields of a succeeded job.
std::string outcome_text(const JobOutcome& outcome);

// A job's progress in percent of its target simulated time ("45.2%"); "-" when unknown.
std::string progress_percent(const kerf::v1::Progress& progress);

// Labels as "k=v,k2=v2", sorted by key.
std::string labels_text(const google::protobuf::Map<std::string, std::string>& labels);

// list: id, state, hash (12), priority, labels, submitted (UTC), progress.
std::string jobs_table(const kerf::v1::ListResponse& response);

// query: the result columns that have a table title.
std::string query_table(const kerf::v1::QueryResultsResponse& response);

}  // namespace kerf::client
