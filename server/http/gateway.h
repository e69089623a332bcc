// kerf-server's HTTP face (--http HOST:PORT), read-only: the web dashboard's files, and the
// JSON and event-stream API it reads, over the same JobManager the gRPC service uses.
//
//   GET /                          the dashboard (clients/web, built into the server)
//   GET /api/jobs                  List: ?state=RUNNING (repeatable) &label=KEY=VALUE (repeatable)
//                                  &limit=N &page_token=T; the ListResponse as JSON
//   GET /api/results               QueryResults, the lab's result database: ?range=FIELD=MIN:MAX
//                                  (repeatable; a bound may be left out) &grit=F500
//                                  (repeatable) &model_version=V ("*": all) &limit=N
//                                  &page_token=T; the QueryResultsResponse as JSON
//   GET /api/jobs/ID               the Job
//   GET /api/jobs/ID/result        the ResultResponse (409 while the job is not finished)
//   GET /api/jobs/ID/snapshot      one snapshot from a succeeded job's run record: ?index=K
//                                  (0 the first, negative from the end; default -1, the
//                                  last) as {"index", "count", "snapshot"}
//   GET /api/jobs/ID/time_series   a succeeded job's recorded time series, thinned to at most
//                                  ?max_points=N rows (2 to 100000, default 1000) with the
//                                  first and the last (http/time_series_json.h)
//   GET /api/jobs/ID/events        Watch as Server-Sent Events: `job`, `progress`, `snapshot`,
//                                  `result`, each a JSON message; then `end` (the job is done)
//                                  or `closed` (the server is stopping). ?snapshots=0 leaves
//                                  snapshots out.
//   GET /healthz                   "ok"
//
// JSON is protobuf's mapping with the proto field names (job_id, sim_time_s), every field
// written out, enums by name, and 64-bit integers as strings (the time series, not a message, has
// its own: plain numbers). Errors are {"error": "..."} with
// the status the gRPC code maps to (400, 404, 409, 429, 503, 500). Nothing here submits or
// cancels: that stays with the clients, over gRPC.
#pragma once

#include <span>

#include "http/http_server.h"
#include "http/web_assets.h"
#include "service/job_manager.h"

namespace kerf::server::http {

class Gateway {
 public:
  Gateway(JobManager& manager, std::span<const Asset> assets) : manager_(manager), assets_(assets) {}

  // The Server's handler.
  void handle(const Request& request, Connection& connection);

  // How long an idle event stream goes between keep-alive comments (a proxy or browser that
  // sees nothing for long may drop it).
  static constexpr int kKeepAliveMs = 15'000;

  // A time series' rows when the request names none (a plot's worth), and at most.
  static constexpr long long kDefaultTimeSeriesPoints = 1000;
  static constexpr long long kMostTimeSeriesPoints = 100'000;

 private:
  void list(const Request& request, Connection& connection);
  void results(const Request& request, Connection& connection);
  void events(const Request& request, Connection& connection, const std::string& job_id);
  void recorded_snapshot(const Request& request, Connection& connection, const std::string& job_id);
  void recorded_time_series(const Request& request, Connection& connection, const std::string& job_id);

  JobManager& manager_;
  std::span<const Asset> assets_;
};

}  // namespace kerf::server::http
