// kerf-worker --server HOST:PORT [--name NAME] [--scratch DIR] [--slots N] [--max-jobs N]: runs
// a kerf-server's queued jobs on this machine. Each slot leases the next job, runs it with the
// engine's run loop (the bits of a run on the server itself), reports its progress, uploads
// its record and completes it, then asks again; an idle slot's request waits on the server (a
// long poll), so that a job starts the moment it is submitted. SIGTERM or SIGINT stop it: a
// running job stops, its record (with a checkpoint) goes to the server, and the server queues
// it again, to go on from the checkpoint.
#include <grpcpp/grpcpp.h>
#include <unistd.h>

#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "kerf/v1/worker.grpc.pb.h"
#include "kerf/channel/channel.h"
#include "leased_run.h"
#include "worker_options.h"

namespace {

using kerf::worker::WorkerOptions;

constexpr double kLeaseWaitS = 20.0;  // how long one Lease may wait for work on the server

std::string default_name() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "unknown");
  return std::string(host) + "/" + std::to_string(getpid());
}

// What the slots share: the stop, its wake-up, and the count of jobs taken against --max-jobs.
struct Shared {
  std::atomic<bool> stopping{false};
  std::mutex mutex;
  std::condition_variable woken;
  std::atomic<int> taken{0};
  std::vector<grpc::ClientContext*> waiting;  // the slots' long polls, cancelled by the stop
  std::atomic<bool> signalled{false};  // the stop came by a signal, not from the slots
  std::atomic<bool> refused{false};    // the server refused this worker's token: exit 2

  // Stops every slot: their long polls are cancelled.
  void stop() {
    std::lock_guard lock(mutex);
    stopping = true;
    for (grpc::ClientContext* context : waiting) context->TryCancel();
    woken.notify_all();
  }

  // Sleeps for `seconds` or until the worker stops.
  void pause(double seconds) {
    std::unique_lock lock(mutex);
    woken.wait_for(lock, std::chrono::duration<double>(seconds), [&] { return stopping.load(); });
  }
};

void slot_loop(const WorkerOptions& options, const std::string& name, const std::string& scratch,
               kerf::v1::WorkerService::Stub& stub, Shared& shared) {
  bool unreachable = false;
  while (!shared.stopping) {
    if (options.max_jobs > 0 && shared.taken.fetch_add(1) >= options.max_jobs) return;
    kerf::v1::LeaseRequest request;
    request.set_worker(name);
    request.set_wait_s(kLeaseWaitS);  // a long poll: a job submitted meanwhile starts at once
    kerf::v1::LeaseResponse lease;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(static_cast<int>(kLeaseWaitS) + 10));
    // This worker's stop cancels the wait.
    const grpc::Status status = [&] {
      std::unique_lock lock(shared.mutex);
      shared.waiting.push_back(&context);
      lock.unlock();
      const grpc::Status s = shared.stopping ? grpc::Status::CANCELLED : stub.Lease(&context, request, &lease);
      lock.lock();
      std::erase(shared.waiting, &context);
      return s;
    }();
    if (shared.stopping) {
      if (options.max_jobs > 0) shared.taken.fetch_sub(1);
      // A lease given just as the stop came: hand it back at once (Complete as interrupted).
      if (status.ok() && !lease.lease_id().empty()) kerf::worker::run_lease(stub, lease, scratch, shared.stopping);
      return;
    }
    if (status.error_code() == grpc::StatusCode::UNAUTHENTICATED ||
        status.error_code() == grpc::StatusCode::PERMISSION_DENIED) {
      // No retry makes a refused token good: say so once and stop, rather than ask for ever.
      if (!shared.refused.exchange(true)) {
        std::fprintf(stderr, "kerf-worker: %s refuses this worker: %s\n", options.server.c_str(),
                     status.error_message().c_str());
      }
      shared.stop();
      return;
    }
    if (!status.ok() || lease.lease_id().empty()) {
      if (options.max_jobs > 0) shared.taken.fetch_sub(1);
      if (!status.ok()) {
        if (!unreachable) {
          std::fprintf(stderr, "kerf-worker: %s: %s; asking again every 2 s\n", options.server.c_str(),
                       status.error_message().c_str());
        }
        unreachable = true;
        shared.pause(2.0);
      } else {
        if (unreachable) std::fprintf(stderr, "kerf-worker: %s answers again\n", options.server.c_str());
        unreachable = false;
        if (lease.retry_after_s() > 0.0) shared.pause(lease.retry_after_s());  // a server that did not wait
      }
      continue;
    }
    unreachable = false;
    const kerf::v1::Job& job = lease.job();
    std::fprintf(stderr, "kerf-worker: %s: attempt %d\n", job.job_id().c_str(), job.attempts());
    const kerf::worker::LeaseEnd end = kerf::worker::run_lease(stub, lease, scratch, shared.stopping);
    std::fprintf(stderr, "kerf-worker: %s: %s (%s)\n", job.job_id().c_str(),
                 end.completed ? end.state.c_str() : "dropped", end.message.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  WorkerOptions options;
  if (int status = kerf::worker::parse_worker_options(argc, argv, options); status >= 0) return status;
  const std::string name = options.name.empty() ? default_name() : options.name;
  const bool own_scratch = options.scratch.empty();
  const std::string scratch =
      own_scratch ? (std::filesystem::temp_directory_path() / ("kerf-worker-" + std::to_string(getpid()))).string()
                  : options.scratch;
  std::error_code made;
  std::filesystem::create_directories(scratch, made);
  if (made) {
    std::fprintf(stderr, "kerf-worker: --scratch %s: %s\n", scratch.c_str(), made.message().c_str());
    return 2;
  }

  // Signals are taken by one thread with sigwait (blocked everywhere else, the gRPC threads too).
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(32 << 20);
  kerf::channel::ChannelSecurity security;
  try {
    security = kerf::channel::channel_security(options.token_file, options.ca_file);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-worker: %s\n", e.what());
    return 2;
  }
  auto channel = kerf::channel::open_channel(options.server, security, arguments);
  auto stub = kerf::v1::WorkerService::NewStub(channel);
  std::printf("kerf-worker: %s pulling jobs from %s, %d slot%s, scratch %s\n", name.c_str(), options.server.c_str(),
              options.slots, options.slots == 1 ? "" : "s", scratch.c_str());
  std::fflush(stdout);

  Shared shared;
  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    if (!shared.stopping) {
      shared.signalled = true;
      std::fprintf(stderr, "kerf-worker: %s: stopping; running jobs go back to the server's queue\n",
                   signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
    }
    shared.stop();
  });
  std::vector<std::thread> slots;
  for (int s = 0; s < options.slots; ++s) {
    slots.emplace_back([&] { slot_loop(options, name, scratch, *stub, shared); });
  }
  for (std::thread& t : slots) t.join();
  if (!shared.signalled) {  // --max-jobs done, or the token refused: wake the signal thread to end it
    shared.stopping = true;
    kill(getpid(), SIGTERM);
  }
  stopper.join();
  if (own_scratch) std::filesystem::remove_all(scratch, made);
  return shared.refused ? 2 : 0;
}
