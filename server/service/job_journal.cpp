#include "service/job_journal.h"

#include <cstdio>

namespace kerf::server {

std::shared_ptr<const JobJournal::Write> JobJournal::record(const kerf::v1::Job& job, bool insert) {
  auto write = std::make_shared<Write>();
  write->job = job;
  write->insert = insert;
  std::lock_guard lock(mutex_);
  queue_.push_back(write);
  newest_[job.job_id()] = write;
  return write;
}

void JobJournal::flush() {
  std::lock_guard writing(write_mutex_);
  std::deque<std::shared_ptr<Write>> batch;
  {
    std::lock_guard lock(mutex_);
    batch.swap(queue_);
  }
  for (const std::shared_ptr<Write>& write : batch) {
    try {
      if (write->insert) {
        store_.insert_job(write->job);
      } else {
        store_.update_job(write->job);
      }
    } catch (const store::StoreError& e) {
      write->error = e.what();
      if (!write->insert) std::fprintf(stderr, "kerf-server: %s\n", e.what());  // an insert's caller answers it
    }
    std::lock_guard lock(mutex_);
    const auto it = newest_.find(write->job.job_id());
    if (it != newest_.end() && it->second == write) newest_.erase(it);
  }
}

std::optional<kerf::v1::Job> JobJournal::pending(const std::string& job_id) const {
  std::lock_guard lock(mutex_);
  const auto it = newest_.find(job_id);
  if (it == newest_.end()) return std::nullopt;
  return it->second->job;
}

}  // namespace kerf::server
