#include "service/record_bound.h"

#include <algorithm>
#include <cmath>

namespace kerf::server {

namespace {

// Measured on the reference scene at 20 m/s (40 grains, 2001 snapshots in 2e-4 s, 89 events):
// a snapshot takes about 15 kB with HDF5's own overhead, of which the grains ~3.8 kB and a
// surface cut by 89 events ~12 kB. The figures below are several times those.
constexpr double kSnapshotOverheadBytes = 16e3;    // a group, five datasets, their headers
constexpr double kBytesPerGrainPerSnapshot = 24 * 16.0;  // 24 vertices of two doubles: more than a grain has
constexpr double kSurfaceBytesPerSnapshot = 256e3;  // 16384 vertices: a surface cut by thousands of events
constexpr double kFixedBytes = 32e6;               // the events, the scene, the file's own
constexpr double kCheckpointBytesPerGrain = 16e3;  // a grain's state, history and contacts, several times over
constexpr double kMostSnapshots = 1e5;             // the server's limit on snapshots a run (limits.h)

}  // namespace

std::int64_t most_record_bytes(const kerf::v1::Scene& resolved) {
  const double interval = resolved.output().snapshot_interval_s();
  const double sim_time = resolved.run().sim_time_s();
  const double snapshots = interval > 0.0 ? std::min(kMostSnapshots, std::ceil(sim_time / interval) + 2.0) : 2.0;
  const double per_snapshot =
      kSnapshotOverheadBytes + kBytesPerGrainPerSnapshot * resolved.grains().count() + kSurfaceBytesPerSnapshot;
  return static_cast<std::int64_t>(kFixedBytes + kCheckpointBytesPerGrain * resolved.grains().count() +
                                   snapshots * per_snapshot);
}

}  // namespace kerf::server
