#include "server_options.h"

#include <algorithm>
#include <cstdio>
#include <thread>
#include <vector>

#include "kerf/util/checked_command_line.h"

namespace kerf::server {

int parse_server_options(int argc, char** argv, ServerOptions& o) {
  const std::vector<CheckedOption> options = {
      {"--listen", "HOST:PORT", "where to serve gRPC (default 127.0.0.1:50051; port 0 picks a free one)", "HOST:PORT",
       [&](const std::string& v) { o.listen = v; return v.rfind(':') != std::string::npos; }},
      {"--db", "FILE", "the SQLite database: job queue and result store (default kerf.db)", "a file",
       [&](const std::string& v) { o.db_path = v; return !v.empty(); }},
      {"--data-dir", "DIR", "where run records (HDF5) are kept (default kerf-data)", "a folder",
       [&](const std::string& v) { o.data_dir = v; return !v.empty(); }},
      {"--workers", "N",
       "simulations run at once on this machine (default: one per core; 0: none, every job waits for a "
       "kerf-worker)",
       "a whole number in [0, 256] (0: remote workers only)",
       [&](const std::string& v) { return parse_number_text(v, o.workers) && o.workers >= 0 && o.workers <= 256; }},
      {"--max-queue", "N", "jobs waiting at most; a submit beyond is refused, to retry later", "a whole number >= 1",
       [&](const std::string& v) { return parse_number_text(v, o.limits.max_queued) && o.limits.max_queued >= 1; }},
      {"--max-grains", "N", "grains a submitted scene may have at most", "a whole number >= 1",
       [&](const std::string& v) { return parse_number_text(v, o.limits.max_grains) && o.limits.max_grains >= 1; }},
      {"--max-sim-time", "SECONDS", "simulated seconds a submitted scene may ask at most", "seconds > 0",
       [&](const std::string& v) { return parse_number_text(v, o.limits.max_sim_time_s) && o.limits.max_sim_time_s > 0.0; }},
      {"--max-job-steps", "N", "steps a job may take; a run that reaches them fails, naming this (default 1e10)",
       "a whole number >= 1000",
       [&](const std::string& v) {
         double steps = 0.0;
         if (!parse_number_text(v, steps) || !(steps >= 1000.0 && steps <= 9e18)) return false;
         o.limits.max_job_steps = static_cast<long long>(steps);
         return true;
       }},
      {"--max-query-rows", "N", "rows in one QueryResults or List answer (default 1000; more come in pages)",
       "a whole number >= 1",
       [&](const std::string& v) { return parse_number_text(v, o.limits.max_query_rows) && o.limits.max_query_rows >= 1; }},
      {"--checkpoint-interval", "SECONDS", "wall time between checkpoints of a running job (default 30)", "seconds >= 0",
       [&](const std::string& v) { return parse_number_text(v, o.checkpoint_interval_s) && o.checkpoint_interval_s >= 0.0; }},
      {"--max-record-gb", "GB", "disk for the run records of finished jobs, oldest deleted first (default 0: no limit)",
       "gigabytes in [0, 1e6] (0: no limit)",
       [&](const std::string& v) {
         double gb = 0.0;
         if (!parse_number_text(v, gb) || !(gb >= 0.0 && gb <= 1e6)) return false;
         o.max_record_bytes = static_cast<std::uintmax_t>(gb * 1e9);
         return true;
       }},
      {"--db-sync", "full|normal",
       "full: every change of a job is on disk before it is answered (the default); normal: a power loss may "
       "undo the last ones (their jobs run again)",
       "full or normal",
       [&](const std::string& v) {
         o.db_sync_full = v == "full";
         return v == "full" || v == "normal";
       }},
      {"--http", "HOST:PORT", "also serve the web dashboard and its read-only JSON API there (default: not)", "HOST:PORT",
       [&](const std::string& v) { o.http_listen = v; return !v.empty(); }},
      {"--worker-listen", "HOST:PORT",
       "serve kerf-workers (the WorkerService) there, and not on --listen (default: on --listen)", "HOST:PORT",
       [&](const std::string& v) { o.worker_listen = v; return v.rfind(':') != std::string::npos; }},
      {"--token-file", "FILE",
       "who may do what: lines of NAME ROLE TOKEN, role submit, read or worker (default: none, and then "
       "loopback addresses only)",
       "a file",
       [&](const std::string& v) { o.token_file = v; return !v.empty(); }},
      {"--tls-cert", "FILE", "serve gRPC and HTTP over TLS with this certificate chain (PEM; with --tls-key)",
       "a file", [&](const std::string& v) { o.tls_cert_file = v; return !v.empty(); }},
      {"--tls-key", "FILE", "the private key of --tls-cert (PEM)", "a file",
       [&](const std::string& v) { o.tls_key_file = v; return !v.empty(); }},
      {"--keep-jobs", "DAYS",
       "finished jobs leave the job table this long after they ended; their results stay (default 90; 0: "
       "for ever)",
       "days >= 0 (0: for ever)",
       [&](const std::string& v) {
         double days = 0.0;
         if (!parse_number_text(v, days) || !(days >= 0.0 && days <= 1e5)) return false;
         o.keep_jobs_s = days * 86400.0;
         return true;
       }},
      {"--verify-fraction", "F",
       "run this share of remote workers' results again here, and fail a job whose digest differs (default 0)",
       "a number in [0, 1]",
       [&](const std::string& v) {
         return parse_number_text(v, o.verify_fraction) && o.verify_fraction >= 0.0 && o.verify_fraction <= 1.0;
       }},
      {"--worker-timeout", "SECONDS",
       "a kerf-worker's job goes back to the queue when the worker has not reported for this long (default 30)",
       "seconds in [1, 3600]",
       [&](const std::string& v) {
         return parse_number_text(v, o.worker_timeout_s) && o.worker_timeout_s >= 1.0 && o.worker_timeout_s <= 3600.0;
       }},
  };
  CLI::App app("kerf-server: queues simulation jobs onto a pool of workers, streams their progress and "
               "keeps every result in a shared SQLite database.",
               "kerf-server");
  app.footer("SIGTERM, SIGINT or SIGHUP stop it; running jobs are checkpointed and go on after a restart. A "
             "second one stops it at once; its running jobs go on from their last periodic checkpoint.");
  app.get_formatter()->column_width(26);
  if (const int code = parse_checked(app, options, argc, argv, "kerf-server"); code >= 0) return code;
  if (o.tls_cert_file.empty() != o.tls_key_file.empty()) {
    std::fprintf(stderr, "kerf-server: --tls-cert and --tls-key go together: give both, or neither\n");
    return 2;
  }
  if (o.workers < 0) o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.verify_fraction > 0.0 && o.workers == 0) {
    std::fprintf(stderr, "kerf-server: --verify-fraction %g needs this server to run jobs itself: --workers 1 or more\n",
                 o.verify_fraction);
    return 2;
  }
  return -1;
}

}  // namespace kerf::server
