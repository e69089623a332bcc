// The wall clock as the jobs record it: seconds since the Unix epoch.
#pragma once

#include <chrono>

namespace kerf::server {

inline double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace kerf::server
