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

StepThreads::StepThreads(int threads) : next_chunk_(static_cast<size_t>(threads)) {
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this, k] { helper_loop(k); });
}

StepThreads::~StepThreads() {
  stopping_.store(true, std::memory_order_release);
  round_.fetch_add(1, std::memory_order_acq_rel);
  round_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void StepThreads::work_on_chunks(int self) {
  // Its own share first, in order; then what is left of the others' (a thread that was not
  // scheduled, when there are more threads than free cores, does not hold up the round).
  const int shares = threads();
  for (int d = 0; d < shares; ++d) {
    const int share = (self + d) % shares;
    const size_t last = share_end(share);
    for (;;) {
      const size_t k = next_chunk_[share].value.fetch_add(1, std::memory_order_relaxed);
      if (k >= last) break;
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
}

size_t StepThreads::share_end(int share) const {
  return chunks_ * static_cast<size_t>(share + 1) / static_cast<size_t>(threads());
}

void StepThreads::run(size_t count, size_t chunk, Call call, void* context) {
  count_ = count;
  chunk_ = chunk;
  chunks_ = (count + chunk - 1) / chunk;
  for (int share = 0; share < threads(); ++share) {
    next_chunk_[share].value.store(share == 0 ? 0 : share_end(share - 1), std::memory_order_relaxed);
  }
  call_ = call;
  context_ = context;
  error_ = nullptr;
  open_round_.store(round_.load(std::memory_order_relaxed) + 1, std::memory_order_seq_cst);
  round_.fetch_add(1, std::memory_order_acq_rel);  // publishes the job above
  round_.notify_all();
  // Every chunk is taken once this returns (it takes what the others have not); the round
  // then closes, and ends once no helper is inside it. A helper that comes late (it was not
  // scheduled: more threads than free cores) finds it closed and does not hold it up.
  work_on_chunks(0);
  open_round_.store(0, std::memory_order_seq_cst);
  for (int spins = 0; helpers_inside_.load(std::memory_order_seq_cst) != 0; ++spins) {
    if (spins < kSpinsBeforeSleep) {
      cpu_pause();
    } else {
      const int inside = helpers_inside_.load(std::memory_order_seq_cst);
      if (inside != 0) helpers_inside_.wait(inside, std::memory_order_seq_cst);
    }
  }
  if (error_) std::rethrow_exception(error_);
}

void StepThreads::helper_loop(int self) {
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
    // In only while the round is open: after the caller closed it, the job's fields may
    // already be the next round's (seq_cst: either this sees it closed, or the caller sees
    // this inside and waits).
    helpers_inside_.fetch_add(1, std::memory_order_seq_cst);
    if (open_round_.load(std::memory_order_seq_cst) == now) work_on_chunks(self);
    if (helpers_inside_.fetch_sub(1, std::memory_order_seq_cst) == 1) helpers_inside_.notify_all();
  }
}

}  // namespace kerf
