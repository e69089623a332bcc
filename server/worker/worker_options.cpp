#include "worker_options.h"

#include <cstdio>
#include <string_view>

namespace kerf::worker {

namespace {

const char* const kUsage =
    "usage: kerf-worker [--server HOST:PORT] [--name NAME] [--scratch DIR] [--slots N] [--max-jobs N]\n"
    "  --server    the kerf-server to pull jobs from (default 127.0.0.1:50051)\n"
    "  --name      this worker's name in the server's log and the results (default HOST/PID)\n"
    "  --scratch   where a run's record is written before it is uploaded (default: a folder in /tmp)\n"
    "  --slots     jobs run at once (default 1; one per core this machine gives kerf)\n"
    "  --max-jobs  exit after this many jobs (default 0: until stopped)\n"
    "SIGTERM or SIGINT stop it: running jobs stop, their records go to the server, and the\n"
    "server queues them again.\n";

int usage_error(const std::string& message) {
  std::fprintf(stderr, "kerf-worker: %s\n%s", message.c_str(), kUsage);
  return 2;
}

bool whole_number(const std::string& text, int low, int high, int& out) {
  std::size_t used = 0;
  try {
    const long value = std::stol(text, &used);
    if (used != text.size() || value < low || value > high) return false;
    out = static_cast<int>(value);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int parse_worker_options(int argc, char** argv, WorkerOptions& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 >= argc) return usage_error(flag + " needs a value");
    const std::string value = argv[++i];
    bool ok = true;
    std::string allowed;
    if (flag == "--server") {
      allowed = "HOST:PORT";
      o.server = value;
      ok = value.rfind(':') != std::string::npos;
    } else if (flag == "--name") {
      allowed = "a name without spaces";
      o.name = value;
      ok = !value.empty() && value.find_first_of(" \t\n") == std::string::npos;
    } else if (flag == "--scratch") {
      allowed = "a folder";
      o.scratch = value;
      ok = !value.empty();
    } else if (flag == "--slots") {
      allowed = "a whole number in [1, 256]";
      ok = whole_number(value, 1, 256, o.slots);
    } else if (flag == "--max-jobs") {
      allowed = "a whole number >= 0 (0: no limit)";
      ok = whole_number(value, 0, 1'000'000'000, o.max_jobs);
    } else {
      return usage_error("unknown option '" + flag + "'");
    }
    if (!ok) return usage_error(flag + " " + value + ": not a valid value; it takes " + allowed);
  }
  return -1;
}

}  // namespace kerf::worker
