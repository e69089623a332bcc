// The threads one world's step runs on: the calling thread and `threads - 1` helpers that
// wait between steps. for_chunks() hands out the chunks of a range to whichever thread is
// free; the step gives it only work whose result does not depend on which thread did it (one
// pair's overlap and force, one body's rotation), and sums the results afterwards on one
// thread in a fixed order, so that a run is the same to the bit for any number of threads.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace kerf {

class StepThreads {
 public:
  // `threads` >= 1 in all (1: no helpers, every call runs inline).
  explicit StepThreads(int threads);
  ~StepThreads();
  StepThreads(const StepThreads&) = delete;
  StepThreads& operator=(const StepThreads&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  // Calls body(begin, end) on consecutive chunks that cover [0, count) exactly once, and
  // returns when every chunk is done. An exception thrown by a chunk is rethrown here (the
  // first chunk's, in chunk order, when several throw).
  template <class Body>
  void for_chunks(size_t count, size_t chunk, Body&& body) {
    if (helpers_.empty() || count <= chunk) {
      if (count > 0) body(size_t{0}, count);
      return;
    }
    run(count, chunk, [](void* context, size_t begin, size_t end) { (*static_cast<Body*>(context))(begin, end); },
        &body);
  }

 private:
  using Call = void (*)(void*, size_t, size_t);
  void run(size_t count, size_t chunk, Call call, void* context);
  void work_on_chunks();
  void helper_loop();

  std::vector<std::thread> helpers_;
  // The job of the current round; written before `round_` moves on, read after.
  size_t count_ = 0, chunk_ = 1;
  Call call_ = nullptr;
  void* context_ = nullptr;
  std::atomic<size_t> next_chunk_{0};
  std::atomic<uint64_t> round_{0};
  std::atomic<int> busy_helpers_{0};
  std::atomic<bool> stopping_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
  size_t error_chunk_ = 0;
};

// 0: every core of the machine; else the count itself.
int resolve_thread_count(int threads);

}  // namespace kerf
