// The run's progress, snapshots and result as the messages of proto/kerf/v1/run.proto: what
// kerf-sim --json, the server, its workers and every client print and store.
#pragma once

#include "kerf/io/run_record.h"
#include "kerf/run/scene_run.h"
#include "kerf/v1/run.pb.h"

namespace kerf {

kerf::v1::Progress to_message(const RunProgress& progress);
kerf::v1::Snapshot to_message(const RunSnapshot& snapshot);
// A snapshot read back from a run record, whose window is the scene's.
kerf::v1::Snapshot to_message(const RecordedSnapshot& snapshot, double window_length_m);
kerf::v1::RunResult to_message(const RunResult& result);

}  // namespace kerf
