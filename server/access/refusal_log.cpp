#include "access/refusal_log.h"

#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace kerf::server {

void log_refusal(std::string_view what, std::string_view peer, std::string_view why) {
  static std::mutex mutex;
  static std::chrono::steady_clock::time_point minute_began{};
  static int logged = 0;
  static long long dropped = 0;
  const auto now = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex);
  if (now - minute_began >= std::chrono::minutes(1)) {
    if (dropped > 0) std::fprintf(stderr, "kerf-server: %lld more refusals in the last minute not logged\n", dropped);
    minute_began = now;
    logged = 0;
    dropped = 0;
  }
  if (logged >= kLinesPerMinute) {
    ++dropped;
    return;
  }
  ++logged;
  // The peer and request are the caller's words: only their start, as in error messages.
  const std::string_view short_peer = peer.substr(0, 80);
  const std::string_view short_what = what.substr(0, 120);
  std::fprintf(stderr, "kerf-server: refused %.*s from %.*s: %.*s\n", static_cast<int>(short_what.size()),
               short_what.data(), static_cast<int>(short_peer.size()), short_peer.data(), static_cast<int>(why.size()),
               why.data());
  std::fflush(stderr);
}

}  // namespace kerf::server
