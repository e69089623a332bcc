// The dashboard's signed-in browsers: a session id (128 random bits, in an HttpOnly cookie)
// for the caller whose token signed in. The token itself never goes back to the browser, and a
// session ends on sign-out, after kIdleS without a request, or when the server restarts.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "access/access.h"

namespace kerf::server::http {

class Sessions {
 public:
  static constexpr double kIdleS = 12 * 3600.0;
  // Beyond it the least recently used session ends: sign-ins in a loop cannot fill memory.
  static constexpr std::size_t kMostSessions = 4096;

  // A new session for `caller`: its id, for the cookie.
  std::string open(const Caller& caller);
  // The caller of a live session (and it is used now), or nothing.
  std::optional<Caller> find(const std::string& id);
  void close(const std::string& id);
  std::size_t size();

  // For tests: the clock sessions age by.
  using Clock = std::chrono::steady_clock;
  void set_now_for_test(Clock::time_point now) { fixed_now_ = now; }

 private:
  struct Session {
    Caller caller;
    Clock::time_point last_used;
  };
  Clock::time_point now() const { return fixed_now_ ? *fixed_now_ : Clock::now(); }

  std::mutex mutex_;
  std::map<std::string, Session> sessions_;
  std::optional<Clock::time_point> fixed_now_;
};

}  // namespace kerf::server::http
