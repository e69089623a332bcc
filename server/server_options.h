// The command line of kerf-server.
#pragma once

#include <cstdint>
#include <string>

#include "service/limits.h"

namespace kerf::server {

struct ServerOptions {
  std::string listen = "127.0.0.1:50051";
  std::string db_path = "kerf.db";
  std::string data_dir = "kerf-data";
  int workers = -1;  // -1: one per core; 0: none here, remote workers (kerf-worker) only
  double worker_timeout_s = 30.0;  // a remote worker's lease expires after this long unheard
  double checkpoint_interval_s = 30.0;
  std::string http_listen;  // --http HOST:PORT; empty: no HTTP gateway
  std::string worker_listen;  // --worker-listen HOST:PORT; empty: the WorkerService on --listen
  std::string token_file;  // --token-file; empty: open, loopback addresses only (access/access.h)
  std::string tls_cert_file;  // --tls-cert and --tls-key: PEM files, for gRPC and HTTP alike
  std::string tls_key_file;
  double verify_fraction = 0.0;  // --verify-fraction: remote results run again here
  double keep_jobs_s = 90 * 86400.0;  // --keep-jobs DAYS: finished jobs leave the job table after
  std::uintmax_t max_record_bytes = 0;  // --max-record-gb, in bytes; 0: no limit
  bool db_sync_full = true;  // --db-sync full (the default) or normal: store/store.h
  ServerLimits limits;
};

// Returns -1 to go on, or the exit code (0 after --help, 2 after a usage error).
int parse_server_options(int argc, char** argv, ServerOptions& options);

}  // namespace kerf::server
