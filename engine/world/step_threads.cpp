#include "world/step_threads.h"

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace kerf {

namespace {

// How long a helper spins before it sleeps on the round counter: longer than the serial
// parts of a step between two parallel ones (tens of microseconds), so that a helper wakes
// without a system call while a run steps; and under a millisecond, so that it sleeps soon
// after the run pauses.
constexpr int kSpinsBeforeSleep = 20000;

inline void cpu_pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

}  // namespace

int resolve_thread_count(int threads) {
  if (threads > 0) return threads;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

StepThreads::StepThreads(int threads) {
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this] { helper_loop(); });
}

StepThreads::~StepThreads() {
  stopping_.store(true, std::memory_order_release);
  round_.fetch_add(1, std::memory_order_acq_rel);
  round_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void StepThreads::work_on_chunks() {
  const size_t chunks = (count_ + chunk_ - 1) / chunk_;
  for (;;) {
    const size_t k = next_chunk_.fetch_add(1, std::memory_order_relaxed);
    if (k >= chunks) return;
    const size_t begin = k * chunk_;
    const size_t end = begin + chunk_ < count_ ? begin + chunk_ : count_;
    try {
      call_(context_, begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_ || k < error_chunk_) {
        error_ = std::current_exception();
        error_chunk_ = k;
      }
    }
  }
}

void StepThreads::run(size_t count, size_t chunk, Call call, void* context) {
  count_ = count;
  chunk_ = chunk;
  call_ = call;
  context_ = context;
  error_ = nullptr;
  next_chunk_.store(0, std::memory_order_relaxed);
  busy_helpers_.store(static_cast<int>(helpers_.size()), std::memory_order_relaxed);
  round_.fetch_add(1, std::memory_order_acq_rel);  // publishes the job above
  round_.notify_all();
  work_on_chunks();
  for (int spins = 0; busy_helpers_.load(std::memory_order_acquire) != 0; ++spins) {
    if (spins < kSpinsBeforeSleep) {
      cpu_pause();
    } else {
      const int busy = busy_helpers_.load(std::memory_order_acquire);
      if (busy != 0) busy_helpers_.wait(busy, std::memory_order_acquire);
    }
  }
  if (error_) std::rethrow_exception(error_);
}

void StepThreads::helper_loop() {
  uint64_t seen = 0;
  for (;;) {
    uint64_t now = round_.load(std::memory_order_acquire);
    for (int spins = 0; now == seen; ++spins) {
      if (spins < kSpinsBeforeSleep) {
        cpu_pause();
      } else {
        round_.wait(seen, std::memory_order_acquire);
      }
      now = round_.load(std::memory_order_acquire);
    }
    seen = now;
    if (stopping_.load(std::memory_order_acquire)) return;
    work_on_chunks();
    if (busy_helpers_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_helpers_.notify_all();
  }
}

}  // namespace kerf
