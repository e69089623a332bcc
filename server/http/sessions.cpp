#include "http/sessions.h"

#include <algorithm>

#include "service/random_id.h"

namespace kerf::server::http {

std::string Sessions::open(const Caller& caller) {
  std::lock_guard lock(mutex_);
  if (sessions_.size() >= kMostSessions) {
    const auto oldest = std::min_element(sessions_.begin(), sessions_.end(), [](const auto& a, const auto& b) {
      return a.second.last_used < b.second.last_used;
    });
    sessions_.erase(oldest);
  }
  std::string id = random_id("s-");
  sessions_[id] = Session{caller, now()};
  return id;
}

std::optional<Caller> Sessions::find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto found = sessions_.find(id);
  if (found == sessions_.end()) return std::nullopt;
  const Clock::time_point t = now();
  if (std::chrono::duration<double>(t - found->second.last_used).count() > kIdleS) {
    sessions_.erase(found);
    return std::nullopt;
  }
  found->second.last_used = t;
  return found->second.caller;
}

void Sessions::close(const std::string& id) {
  std::lock_guard lock(mutex_);
  sessions_.erase(id);
}

std::size_t Sessions::size() {
  std::lock_guard lock(mutex_);
  return sessions_.size();
}

}  // namespace kerf::server::http
