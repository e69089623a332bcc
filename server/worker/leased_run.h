// One leased job, run on this machine: the scene through the same run loop as the server's own
// workers (engine/run), its progress and latest snapshot reported while it runs (each report
// keeps the lease and may say stop), its run record uploaded, the lease completed with the
// result. A job an earlier attempt stopped midway goes on from that attempt's checkpoint (its
// record fetched from the server), to the bits of an uninterrupted run. A lease the server no
// longer holds (cancelled, or expired) ends the run, and the run is dropped.
#pragma once

#include <atomic>
#include <string>

#include "kerf/v1/worker.grpc.pb.h"

namespace kerf::worker {

struct LeaseEnd {
  bool completed = false;  // the server took the outcome (false: the lease was lost, or the server was)
  std::string state;       // the job's state then (SUCCEEDED, FAILED, CANCELLED, QUEUED)
  std::string message;     // what happened, for the log
};

// Runs `lease` (a LeaseResponse with a job) with its record in `scratch`. `stopping` is this
// worker's stop: the run then ends "interrupted" and is handed back for the queue.
LeaseEnd run_lease(kerf::v1::WorkerService::Stub& stub, const kerf::v1::LeaseResponse& lease,
                   const std::string& scratch, const std::atomic<bool>& stopping);

}  // namespace kerf::worker
