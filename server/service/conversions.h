// The engine's run types as the service's messages.
#pragma once

#include "kerf/v1/service.pb.h"
#include "run/scene_run.h"

namespace kerf::server {

kerf::v1::Progress to_message(const RunProgress& progress);
kerf::v1::Snapshot to_message(const RunSnapshot& snapshot);
kerf::v1::RunResult to_message(const RunResult& result);  // with `json` = result_json(result)

double unix_now_s();

}  // namespace kerf::server
