// kerf-server --listen HOST:PORT --db FILE --data-dir DIR [--workers N] [--http HOST:PORT]: the
// lab's job server, and with --http its web dashboard.
// Loopback by default. SIGTERM, SIGINT or SIGHUP stop it gracefully: no new work is taken,
// running jobs write a checkpoint and go back to the queue, the database is closed cleanly; the
// next server takes them up again. A second signal stops it at once. One server per database
// (a lock file beside it).
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <thread>

#include "http/gateway.h"
#include "http/http_server.h"
#include "server_options.h"
#include "server_security.h"
#include "service/job_manager.h"
#include "service/job_service.h"
#include "service/worker_service.h"
#include "store/store.h"

namespace {

const char* signal_name(int signal_number) {
  switch (signal_number) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
  }
  return "a signal";
}

std::string host_name() {
  char buffer[256] = {};
  if (gethostname(buffer, sizeof buffer - 1) != 0) return "unknown";
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  kerf::server::ServerOptions options;
  if (int status = kerf::server::parse_server_options(argc, argv, options); status >= 0) return status;

  // Signals are taken by one thread with sigwait, never by a handler in the middle of a
  // gRPC or SQLite call: block them here, before any thread starts, so every thread inherits it.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGHUP);  // a closed terminal or a service manager's reload: stop cleanly too
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  kerf::server::Access access;
  std::shared_ptr<grpc::ServerCredentials> credentials;
  try {
    access = kerf::server::load_access(options);
    for (const std::string& warning : kerf::server::check_exposure(options, access)) {
      std::fprintf(stderr, "kerf-server: warning: %s\n", warning.c_str());
    }
    credentials = kerf::server::grpc_credentials(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-server: %s\n", e.what());
    return 2;
  }

  // One server per database: a second one would run the same queue twice.
  const std::string lock_path = options.db_path + ".lock";
  const int lock_fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0 || ::flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
    std::fprintf(stderr, "kerf-server: --db %s: %s\n", options.db_path.c_str(),
                 lock_fd < 0 ? ("cannot open its lock file " + lock_path + ": " + std::strerror(errno)).c_str()
                             : ("another kerf-server has this database (it holds " + lock_path +
                                "); stop it first, or give this one its own --db")
                                   .c_str());
    return 2;
  }

  std::unique_ptr<kerf::store::Store> store;
  try {
    store = std::make_unique<kerf::store::Store>(
        options.db_path, options.db_sync_full ? kerf::store::Store::Sync::kFull : kerf::store::Store::Sync::kNormal);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-server: --db %s: %s\n", options.db_path.c_str(), e.what());
    return 2;
  }
  kerf::server::JobManagerConfig config;
  config.data_dir = options.data_dir;
  config.local_executors = options.workers;
  config.limits = options.limits;
  config.host = host_name();
  config.checkpoint_interval_wall_s = options.checkpoint_interval_s;
  config.max_record_bytes = options.max_record_bytes;
  config.lease_timeout_s = options.worker_timeout_s;
  config.verify_fraction = options.verify_fraction;
  config.keep_jobs_s = options.keep_jobs_s;
  std::unique_ptr<kerf::server::JobManager> manager;
  try {
    manager = std::make_unique<kerf::server::JobManager>(*store, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-server: --data-dir %s: %s\n", options.data_dir.c_str(), e.what());
    return 2;
  }
  kerf::server::JobService service(*manager, access);
  kerf::server::WorkerService workers(*manager, access);  // remote kerf-worker processes pull from here

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  // A scene is a few kB: a request far larger is a mistake or an attack. Answers (a query of
  // a thousand rows, a 1 MiB artifact chunk) fit well inside the send limit.
  const auto limit_sizes = [](grpc::ServerBuilder& builder) {
    builder.SetMaxReceiveMessageSize(1 << 20);
    builder.SetMaxSendMessageSize(32 << 20);
  };
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(options.listen, credentials, &port);
  builder.RegisterService(&service);
  if (options.worker_listen.empty()) builder.RegisterService(&workers);
  limit_sizes(builder);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::fprintf(stderr, "kerf-server: --listen %s: cannot listen there\n", options.listen.c_str());
    return 2;
  }
  // Workers on a port of their own, when asked: a firewall can then let the cluster's nodes
  // reach it, and only them.
  std::unique_ptr<grpc::Server> worker_server;
  int worker_port = 0;
  if (!options.worker_listen.empty()) {
    grpc::ServerBuilder worker_builder;
    worker_builder.AddListeningPort(options.worker_listen, credentials, &worker_port);
    worker_builder.RegisterService(&workers);
    limit_sizes(worker_builder);
    worker_server = worker_builder.BuildAndStart();
    if (!worker_server || worker_port == 0) {
      std::fprintf(stderr, "kerf-server: --worker-listen %s: cannot listen there\n", options.worker_listen.c_str());
      server->Shutdown();
      return 2;
    }
  }
  // The dashboard's gateway, only when asked for: a server without --http opens no second port.
  std::unique_ptr<kerf::server::http::Gateway> gateway;
  std::unique_ptr<kerf::server::http::Server> http;
  if (!options.http_listen.empty()) {
    gateway = std::make_unique<kerf::server::http::Gateway>(*manager, kerf::server::http::web_assets(), access,
                                                             !options.tls_cert_file.empty());
    try {
      kerf::server::http::Server::Options http_options;
      http_options.tls_cert_file = options.tls_cert_file;
      http_options.tls_key_file = options.tls_key_file;
      http = std::make_unique<kerf::server::http::Server>(
          options.http_listen,
          [&gateway](const kerf::server::http::Request& r, kerf::server::http::Connection& c) { gateway->handle(r, c); },
          http_options);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "kerf-server: %s\n", e.what());
      server->Shutdown();
      return 2;
    }
  }
  manager->start();
  if (http) http->start();
  server->GetHealthCheckService()->SetServingStatus(true);
  const std::string host = options.listen.substr(0, options.listen.rfind(':'));
  std::string dashboard;
  if (http) {
    dashboard = std::string(", dashboard ") + (http->tls() ? "https://" : "http://") +
                options.http_listen.substr(0, options.http_listen.rfind(':')) + ":" +
                std::to_string(http->port()) + "/";
  }
  std::string worker_port_text;
  if (worker_server) {
    worker_port_text = ", workers on " + options.worker_listen.substr(0, options.worker_listen.rfind(':')) + ":" +
                       std::to_string(worker_port);
  }
  const std::string access_text =
      access.open() ? std::string("open (loopback only)") : std::to_string(access.token_count()) + " tokens";
  // The dashboard's address ends the line: scripts take it from there to the end.
  std::printf("kerf-server: listening on %s:%d%s, %d workers, database %s, data %s, access %s%s%s\n", host.c_str(),
              port, worker_port_text.c_str(), manager->local_executors(), options.db_path.c_str(),
              options.data_dir.c_str(), access_text.c_str(), options.tls_cert_file.empty() ? "" : ", TLS",
              dashboard.c_str());
  std::fflush(stdout);

  // The first stop signal stops cleanly; a second one, while that is under way (a run slow to
  // checkpoint, a worker slow to answer), stops at once: the database is consistent after any
  // commit, and the jobs that were running go on from their last periodic checkpoint.
  std::atomic<bool> stopped{false};
  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    std::fprintf(stderr, "kerf-server: %s: stopping; running jobs are checkpointed and requeued (a second signal stops at once)\n",
                 signal_name(signal_number));
    std::thread forcer([&] {
      const timespec tick{0, 200'000'000};
      while (!stopped) {
        const int second = sigtimedwait(&stop_signals, nullptr, &tick);
        if (second > 0) {
          std::fprintf(stderr, "kerf-server: %s again: stopping now; running jobs go on from their last checkpoint\n",
                       signal_name(second));
          std::_Exit(3);
        }
      }
    });
    server->GetHealthCheckService()->SetServingStatus(false);
    manager->shutdown();  // closes the job feeds: event streams end with `closed`
    if (http) http->stop();
    const auto deadline = std::chrono::system_clock::now() + std::chrono::seconds(5);
    if (worker_server) worker_server->Shutdown(deadline);
    server->Shutdown(deadline);
    stopped = true;
    forcer.join();
  });
  server->Wait();
  stopper.join();
  manager.reset();
  store.reset();
  std::fprintf(stderr, "kerf-server: stopped\n");
  return 0;
}
