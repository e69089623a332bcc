// The threads one world's step runs on: the calling thread and `threads - 1` helpers that
// wait between steps. for_chunks() gives each thread the same contiguous share of a range's
// chunks at every call (and, once done, lets it help with what is left of the others'), so
// that a thread meets the same bodies and pairs step after step, in its own cache: a cache
// line that moves from one core to another costs about 185 ns on the 2-vCPU EPYC development
// machine (docs/performance.md), as much as settling a pair, and chunks handed to whichever
// thread was free moved half of them every step. The step gives it only work whose result
// does not depend on which thread did it (one pair's overlap and force, one block's tally, one
// body's rotation or force sum), and takes every sum in a fixed order, so that a run is the
// same to the bit for any number of threads.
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

  // Calls body(begin, end) once per chunk [k chunk, min((k + 1) chunk, count)), covering
  // [0, count) exactly once, on any number of threads (so that a body may keep one result per
  // chunk); thread t of n first takes chunks [t c / n, (t + 1) c / n) of the c. Returns when
  // every chunk is done. An exception thrown by a chunk is rethrown here (the first chunk's, in
  // chunk order, when several throw).
  template <class Body>
  void for_chunks(size_t count, size_t chunk, Body&& body) {
    if (helpers_.empty() || count <= chunk) {
      for (size_t begin = 0; begin < count; begin += chunk) body(begin, begin + chunk < count ? begin + chunk : count);
      return;
    }
    run(count, chunk, [](void* context, size_t begin, size_t end) { (*static_cast<Body*>(context))(begin, end); },
        &body);
  }

 private:
  using Call = void (*)(void*, size_t, size_t);
  void run(size_t count, size_t chunk, Call call, void* context);
  void work_on_chunks(int self);
  size_t share_end(int share) const;  // one past the last chunk of thread `share`
  void helper_loop(int self);

  std::vector<std::thread> helpers_;
  // The job of the current round; written before `round_` moves on, read after.
  size_t count_ = 0, chunk_ = 1, chunks_ = 0;
  Call call_ = nullptr;
  void* context_ = nullptr;
  // The next chunk of each thread's share, one cache line each (its owner takes them one by
  // one; a thread done with its own share takes from the others').
  struct alignas(64) NextChunk {
    std::atomic<size_t> value{0};
  };
  std::vector<NextChunk> next_chunk_;
  std::atomic<uint64_t> round_{0};
  std::atomic<uint64_t> open_round_{0};    // the round helpers may still join (0: none)
  std::atomic<int> helpers_inside_{0};     // helpers working on the open round
  std::atomic<bool> stopping_{false};
  std::mutex error_mutex_;
  std::exception_ptr error_;
  size_t error_chunk_ = 0;
};

// 0: every core of the machine; else the count itself.
int resolve_thread_count(int threads);

}  // namespace kerf
