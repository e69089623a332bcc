// The engine's run types as the service's messages.
#pragma once

#include "kerf/v1/service.pb.h"
#include "kerf/io/run_record.h"
#include "kerf/run/scene_run.h"

namespace kerf::server {

kerf::v1::Progress to_message(const RunProgress& progress);
kerf::v1::Snapshot to_message(const RunSnapshot& snapshot);
// A snapshot read back from a run record, whose window is the scene's.
kerf::v1::Snapshot to_message(const RecordedSnapshot& snapshot, double window_length_m);
kerf::v1::RunResult to_message(const RunResult& result);  // with `json` = result_json(result)

double unix_now_s();

}  // namespace kerf::server
