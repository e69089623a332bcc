// kerf-server --listen HOST:PORT --db FILE --data-dir DIR [--workers N] [--http HOST:PORT]: the
// lab's job server, and with --http its web dashboard.
// Loopback by default. SIGTERM or SIGINT stop it gracefully: no new work is taken, running
// jobs write a checkpoint and go back to the queue, the database is closed cleanly; the next
// server takes them up again.
#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <thread>

#include "http/gateway.h"
#include "http/http_server.h"
#include "server_options.h"
#include "service/job_manager.h"
#include "service/job_service.h"
#include "service/worker_service.h"
#include "store/store.h"

namespace {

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
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  std::unique_ptr<kerf::store::Store> store;
  try {
    store = std::make_unique<kerf::store::Store>(options.db_path);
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
  std::unique_ptr<kerf::server::JobManager> manager;
  try {
    manager = std::make_unique<kerf::server::JobManager>(*store, config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kerf-server: --data-dir %s: %s\n", options.data_dir.c_str(), e.what());
    return 2;
  }
  kerf::server::JobService service(*manager);
  kerf::server::WorkerService workers(*manager);  // remote kerf-worker processes pull from here

  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort(options.listen, grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  builder.RegisterService(&workers);
  // A scene is a few kB: a request far larger is a mistake or an attack. Answers (a query of
  // a thousand rows, a 1 MiB artifact chunk) fit well inside the send limit.
  builder.SetMaxReceiveMessageSize(1 << 20);
  builder.SetMaxSendMessageSize(32 << 20);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (!server || port == 0) {
    std::fprintf(stderr, "kerf-server: --listen %s: cannot listen there\n", options.listen.c_str());
    return 2;
  }
  // The dashboard's gateway, only when asked for: a server without --http opens no second port.
  std::unique_ptr<kerf::server::http::Gateway> gateway;
  std::unique_ptr<kerf::server::http::Server> http;
  if (!options.http_listen.empty()) {
    gateway = std::make_unique<kerf::server::http::Gateway>(*manager, kerf::server::http::web_assets());
    try {
      http = std::make_unique<kerf::server::http::Server>(
          options.http_listen,
          [&gateway](const kerf::server::http::Request& r, kerf::server::http::Connection& c) { gateway->handle(r, c); });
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
    dashboard = ", dashboard http://" + options.http_listen.substr(0, options.http_listen.rfind(':')) + ":" +
                std::to_string(http->port()) + "/";
  }
  std::printf("kerf-server: listening on %s:%d, %d workers, database %s, data %s%s\n", host.c_str(), port,
              manager->local_executors(), options.db_path.c_str(), options.data_dir.c_str(), dashboard.c_str());
  std::fflush(stdout);

  std::thread stopper([&] {
    int signal_number = 0;
    sigwait(&stop_signals, &signal_number);
    std::fprintf(stderr, "kerf-server: %s: stopping; running jobs are checkpointed and requeued\n",
                 signal_number == SIGTERM ? "SIGTERM" : "SIGINT");
    server->GetHealthCheckService()->SetServingStatus(false);
    manager->shutdown();  // closes the job feeds: event streams end with `closed`
    if (http) http->stop();
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(5));
  });
  server->Wait();
  stopper.join();
  manager.reset();
  store.reset();
  std::fprintf(stderr, "kerf-server: stopped\n");
  return 0;
}
