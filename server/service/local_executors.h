// The server's own executors (kerf-server --workers N): threads that take queued jobs from the
// scheduler the way a remote kerf-worker does, by a lease, and run them here with the engine,
// reporting on the lease and completing it. A local run and a remote one are one path; the
// only difference is that a local run writes its record straight into the archive.
#pragma once

#include <string>
#include <thread>
#include <vector>

#include "service/record_archive.h"
#include "service/scheduler.h"

namespace kerf::server {

struct LocalExecutorConfig {
  int count = 1;
  std::string host;                          // the job's worker and the result's host
  double checkpoint_interval_wall_s = 30.0;  // checkpoints into a running job's record
  long long max_job_steps = 0;               // ServerLimits::max_job_steps; 0: none
};

class LocalExecutors {
 public:
  LocalExecutors(Scheduler& scheduler, RecordArchive& archive, LocalExecutorConfig config);
  ~LocalExecutors();  // join()
  LocalExecutors(const LocalExecutors&) = delete;
  LocalExecutors& operator=(const LocalExecutors&) = delete;

  void start();
  // Returns once every executor has seen the scheduler stop (its run, if any, completed).
  void join();
  int count() const { return config_.count; }

 private:
  void loop();
  void run(const Scheduler::Lease& lease);

  Scheduler& scheduler_;
  RecordArchive& archive_;
  LocalExecutorConfig config_;
  std::vector<std::thread> threads_;
};

}  // namespace kerf::server
