// The limits a server sets on what one job may ask, so that one submit cannot take the
// machine: each is refused with RESOURCE_EXHAUSTED (kOverLimit) naming the field, its value and
// the limit.
#pragma once

#include <cstddef>

#include "kerf/v1/service.pb.h"

namespace kerf::server {

struct ServerLimits {
  unsigned max_grains = 2000;          // grains.count
  double max_sim_time_s = 0.1;         // run.sim_time_s (about 4 h of wall time at 1e5 Pa)
  // run.sim_time_s / snapshot interval, streamed or recorded (a 40-grain snapshot is ~6 kB of
  // the run record: 1e5 of them ~0.6 GB)
  double max_snapshots = 1e5;
  double min_progress_interval_s = 0.1;  // output.progress_interval_s
  std::size_t max_queued = 1000;       // jobs waiting for a worker
  int max_query_rows = 1000;           // rows in one QueryResults or List answer (more come in pages)
  // Labels of a job: how many, and how long a key and a value may be, in bytes.
  int max_labels = 32;
  std::size_t max_label_key_bytes = 64;
  std::size_t max_label_value_bytes = 256;
  // Steps a job may take, across its attempts: a guard against a scene that would run for ever
  // (0.1 s simulated at the reference scene's automatic step is about 2e9).
  long long max_job_steps = 10'000'000'000LL;
};

// Throws ServiceError(kOverLimit) for the first limit `resolved` breaks.
void check_limits(const kerf::v1::Scene& resolved, double stream_snapshot_interval_s, const ServerLimits& limits);

// The same for a submit's labels: their count, and each key's and value's length (an empty key
// is kInvalidArgument).
void check_labels(const google::protobuf::Map<std::string, std::string>& labels, const ServerLimits& limits);

}  // namespace kerf::server
