// The most bytes a run record of a scene can hold, with a margin: what a remote worker may
// upload for one lease. A record is its snapshots (one every output.snapshot_interval_s of
// simulated time, with a time-series row each), its removal events and its checkpoint; the
// bound takes each at more than a run makes of it, so that no honest record comes near it and a
// worker cannot fill the server's disk with one lease.
#pragma once

#include <cstdint>

#include "kerf/v1/scene.pb.h"

namespace kerf::server {

// Of a resolved scene (its defaults written out).
std::int64_t most_record_bytes(const kerf::v1::Scene& resolved);

}  // namespace kerf::server
