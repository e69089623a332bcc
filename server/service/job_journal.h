// The scheduler's writes to the job table, done outside its lock and in its order. A write is
// recorded while the scheduler holds its lock, which fixes its place in the order, and written
// by flush() once the lock is let go: no lease, report or submit waits for SQLite, and a job's
// rows never go back in time (a RUNNING written after its SUCCEEDED would run it again after a
// restart). Until its write is done, a job reads from here (pending()): whoever looks finds
// what the scheduler last made of it, not the row before.
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "kerf/v1/service.pb.h"
#include "store/store.h"

namespace kerf::server {

class JobJournal {
 public:
  // What became of one write, once flush() has written it: `error` is empty if it was stored.
  struct Write {
    kerf::v1::Job job;
    bool insert = false;  // a new job (Store::insert_job), otherwise an update of its row
    std::string error;
  };

  explicit JobJournal(store::Store& store) : store_(store) {}

  // Called under the scheduler's lock. The returned write can be read after a flush().
  std::shared_ptr<const Write> record(const kerf::v1::Job& job, bool insert = false);
  // Writes what is recorded, in order; returns once every write recorded before the call is
  // done (by this call or by another one's). A failed update is logged: the scheduler goes on
  // with the job in memory, as it would with a store that failed under it.
  void flush();
  // The job as its newest write not yet done has it, if there is one.
  std::optional<kerf::v1::Job> pending(const std::string& job_id) const;

 private:
  store::Store& store_;
  std::mutex write_mutex_;     // one flush writes at a time, so that writes keep their order
  mutable std::mutex mutex_;   // guards the three below
  std::deque<std::shared_ptr<Write>> queue_;
  std::map<std::string, std::shared_ptr<Write>> newest_;  // job id -> its newest write not yet done
};

}  // namespace kerf::server
