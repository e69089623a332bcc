// What the server checks of a result a remote worker reports, before it is stored and served
// from the cache: the uploaded record must read back, hold the job's scene, and end in a
// checkpoint that, restored into the job's world on the server and run no further, gives the
// reported result in every field (the digest, the steps, the removal rate and its error, Rz,
// the events, ...) but the wall time. The run checkpoint carries the state and every measure,
// so the server recomputes the result; a worker cannot report numbers its record does not hold.
//
// Consistency is not proof: a worker that fabricates a whole final state with measures to
// match is caught only by running the job again (not done here).
#pragma once

#include <string>

#include "kerf/v1/run.pb.h"
#include "kerf/v1/service.pb.h"

namespace kerf::server {

// The longest the replay may take: a checkpoint from before the reported end would make the
// server run the rest, and a worker could make that long.
inline constexpr double kMostReplayWallS = 30.0;

// Empty when the result is the record's; otherwise why not, for the job's error.
std::string check_worker_result(const kerf::v1::Job& job, const std::string& record_path,
                                const kerf::v1::RunResult& reported);

}  // namespace kerf::server
