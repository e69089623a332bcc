#include "usage.h"

namespace kerf::client {

namespace {

constexpr std::string_view kOverview =
    "usage: kerf [--server HOST:PORT] [--token-file FILE] [--ca FILE] VERB [options]\n"
    "\n"
    "The client of kerf-server. The server is --server, else $KERF_SERVER, else\n"
    "127.0.0.1:50051. A server with tokens takes --token-file, else $KERF_TOKEN, else\n"
    "the file $KERF_TOKEN_FILE; one serving TLS is checked against --ca, else $KERF_CA.\n"
    "\n"
    "verbs:\n"
    "  submit SCENE.json   submit a scene; --watch follows it to the end\n"
    "  watch JOB           follow a job's progress to its end and print its result\n"
    "  result JOB          the result of a finished job\n"
    "  list                the jobs, newest first\n"
    "  cancel JOB          stop a queued or running job\n"
    "  query               the result database, filtered by parameter and result ranges\n"
    "  download JOB        a result's HDF5 run record\n"
    "  help [VERB]         this text, or a verb's\n"
    "\n"
    "exit codes: 0 ok (job succeeded), 1 job failed or cancelled, 2 usage error or bad\n"
    "scene, 3 not found, 4 server unreachable, 5 server out of resources, 6 job not\n"
    "finished, 7 any other error, 8 over a limit of the server, 9 not allowed (token).\n";

constexpr std::string_view kSubmit =
    "usage: kerf [--server HOST:PORT] submit SCENE.json [options]\n"
    "\n"
    "Submits the scene (a JSON file of kerf.v1.Scene; '-' reads standard input). Prints\n"
    "the job id, then 'cached' on a line of its own when the result was already in the store,\n"
    "or 'attached' when the same physics was already queued or running (the job is that one,\n"
    "with its labels; a job still waiting takes the higher priority).\n"
    "\n"
    "  --set KEY=VALUE     override a scene field (dotted path, e.g. wire.speed_m_per_s=5);\n"
    "                      repeatable, checked by the server\n"
    "  --watch             follow the job to its end (progress on stderr), print its result;\n"
    "                      exit 0 only if it succeeded\n"
    "  --json              print one JSON object: job_id, hash, cached, attached (with\n"
    "                      --watch: job_id, hash, cached, state, error, result)\n"
    "  --no-cache          run again even if the result is in the store\n"
    "  --priority N        higher runs first (default 0)\n"
    "  --label KEY=VALUE   a tag for `kerf list --label`; repeatable\n"
    "  --snapshots SECONDS simulated time between surface snapshots streamed to watchers\n";

constexpr std::string_view kWatch =
    "usage: kerf [--server HOST:PORT] watch JOB [--json]\n"
    "\n"
    "Follows the job to its end, with a progress line on stderr, then prints its state and\n"
    "result (--json: one object, as `kerf submit --watch --json`). A finished job answers at\n"
    "once. Exit 0 only if the job succeeded.\n";

constexpr std::string_view kResult =
    "usage: kerf [--server HOST:PORT] result JOB [--json]\n"
    "\n"
    "The state and result of a finished job (--json: the object of `kerf submit --watch\n"
    "--json`). Exit 0 if it succeeded, 1 if it failed or was cancelled, 6 if it has not\n"
    "finished.\n";

constexpr std::string_view kList =
    "usage: kerf [--server HOST:PORT] list [options]\n"
    "\n"
    "The jobs, newest first: id, state, hash, priority, labels, submission time (UTC),\n"
    "progress.\n"
    "\n"
    "  --state S           only jobs in state S (QUEUED, RUNNING, SUCCEEDED, FAILED,\n"
    "                      CANCELLED, CACHE_CHECK); repeatable: any of them\n"
    "  --label KEY=VALUE   only jobs with this label; repeatable: all of them\n"
    "  --limit N           the newest N jobs (default 100; 0: every job)\n"
    "  --json              a JSON array of jobs\n";

constexpr std::string_view kCancel =
    "usage: kerf [--server HOST:PORT] cancel JOB\n"
    "\n"
    "Cancels a queued or running job and prints its state.\n";

constexpr std::string_view kQuery =
    "usage: kerf [--server HOST:PORT] query [options]\n"
    "\n"
    "The succeeded results in the server's database, newest first.\n"
    "\n"
    "  --range FIELD=MIN:MAX  a closed interval on a scene field or a result metric\n"
    "                      (wire.speed_m_per_s=5:20, removal_rate_m_per_s=1e-5:); a bound\n"
    "                      left empty is open; repeatable: all of them\n"
    "  --grit F500         only this grit; repeatable: any of them\n"
    "  --model-version V   results of model version V ('*': every version; default: the\n"
    "                      server's own)\n"
    "  --limit N           the newest N rows only (default 0: every row, fetched from the\n"
    "                      server a page at a time)\n"
    "  --json              a JSON array of rows, each with its scene and result\n"
    "  --csv               CSV with a header row of field names, numbers exact\n";

constexpr std::string_view kDownload =
    "usage: kerf [--server HOST:PORT] download JOB [--out FILE]\n"
    "\n"
    "Downloads the job's HDF5 run record to FILE (default JOB.h5), whole or not at all,\n"
    "and prints the path and its size.\n";

}  // namespace

std::string_view usage_text(std::optional<Verb> verb) {
  if (!verb) return kOverview;
  switch (*verb) {
    case Verb::kSubmit: return kSubmit;
    case Verb::kWatch: return kWatch;
    case Verb::kResult: return kResult;
    case Verb::kList: return kList;
    case Verb::kCancel: return kCancel;
    case Verb::kQuery: return kQuery;
    case Verb::kDownload: return kDownload;
  }
  return kOverview;
}

}  // namespace kerf::client
