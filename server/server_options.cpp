#include "server_options.h"

#include <charconv>
#include <cstdio>
#include <cstring>
#include <thread>

namespace kerf::server {

namespace {

const char* const kUsage =
    "usage: kerf-server [--listen HOST:PORT] [--db FILE] [--data-dir DIR] [--workers N]\n"
    "                   [--max-queue N] [--max-grains N] [--max-sim-time SECONDS]\n"
    "                   [--max-query-rows N] [--checkpoint-interval SECONDS] [--max-record-gb G]\n"
    "                   [--http HOST:PORT] [--worker-timeout SECONDS]\n"
    "  --listen      where to serve gRPC (default 127.0.0.1:50051; port 0 picks a free one)\n"
    "  --db          the SQLite database: job queue and result store (default kerf.db)\n"
    "  --data-dir    where run records (HDF5) are kept (default kerf-data)\n"
    "  --workers     simulations run at once on this machine (default: one per core; 0: none,\n"
    "                every job waits for a kerf-worker)\n"
    "  --max-queue, --max-grains, --max-sim-time: limits on what a submit may ask\n"
    "  --max-query-rows: rows in one QueryResults or List answer (default 1000; more come in pages)\n"
    "  --checkpoint-interval: wall time between checkpoints of a running job (default 30)\n"
    "  --max-record-gb: disk for the run records of finished jobs, oldest deleted first (default 0:\n"
    "                no limit)\n"
    "  --http        also serve the web dashboard and its read-only JSON API there (default: not)\n"
    "  --worker-timeout: a kerf-worker's job goes back to the queue when the worker has not\n"
    "                reported for this long (default 30)\n"
    "SIGTERM or SIGINT stop it; running jobs are checkpointed and go on after a restart.\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "kerf-server: %s\n%s", message.c_str(), kUsage);
  return 2;
}

template <class Number>
bool parse_number(const char* text, Number& out) {
  const char* end = text + std::strlen(text);
  const auto result = std::from_chars(text, end, out);
  return result.ec == std::errc() && result.ptr == end;
}

}  // namespace

int parse_server_options(int argc, char** argv, ServerOptions& o) {
  for (int k = 1; k < argc; ++k) {
    const std::string flag = argv[k];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (k + 1 >= argc) return usage_error("'" + flag + "' needs a value, or is not an option");
    const char* value = argv[++k];
    bool ok = true;
    std::string allowed;  // what the flag takes, for the error
    if (flag == "--listen") {
      allowed = "HOST:PORT";
      o.listen = value;
      ok = o.listen.rfind(':') != std::string::npos;
    } else if (flag == "--db") {
      o.db_path = value;
    } else if (flag == "--data-dir") {
      o.data_dir = value;
    } else if (flag == "--workers") {
      allowed = "a whole number in [0, 256] (0: remote workers only)";
      ok = parse_number(value, o.workers) && o.workers >= 0 && o.workers <= 256;
    } else if (flag == "--worker-timeout") {
      allowed = "seconds in [1, 3600]";
      ok = parse_number(value, o.worker_timeout_s) && o.worker_timeout_s >= 1.0 && o.worker_timeout_s <= 3600.0;
    } else if (flag == "--max-queue") {
      allowed = "a whole number >= 1";
      ok = parse_number(value, o.limits.max_queued) && o.limits.max_queued >= 1;
    } else if (flag == "--max-grains") {
      allowed = "a whole number >= 1";
      ok = parse_number(value, o.limits.max_grains) && o.limits.max_grains >= 1;
    } else if (flag == "--max-sim-time") {
      allowed = "seconds > 0";
      ok = parse_number(value, o.limits.max_sim_time_s) && o.limits.max_sim_time_s > 0.0;
    } else if (flag == "--max-query-rows") {
      allowed = "a whole number >= 1";
      ok = parse_number(value, o.limits.max_query_rows) && o.limits.max_query_rows >= 1;
    } else if (flag == "--checkpoint-interval") {
      allowed = "seconds >= 0";
      ok = parse_number(value, o.checkpoint_interval_s) && o.checkpoint_interval_s >= 0.0;
    } else if (flag == "--max-record-gb") {
      allowed = "gigabytes in [0, 1e6] (0: no limit)";
      double gb = 0.0;
      ok = parse_number(value, gb) && gb >= 0.0 && gb <= 1e6;
      if (ok) o.max_record_bytes = static_cast<std::uintmax_t>(gb * 1e9);
    } else if (flag == "--http") {
      allowed = "HOST:PORT";
      o.http_listen = value;
      ok = !o.http_listen.empty();
    } else {
      return usage_error("unknown option '" + flag + "'");
    }
    if (!ok) return usage_error(flag + " " + value + ": not a valid value; it takes " + allowed);
  }
  if (o.workers < 0) o.workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return -1;
}

}  // namespace kerf::server
