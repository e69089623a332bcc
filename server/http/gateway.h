// kerf-server's HTTP face (--http HOST:PORT): the web dashboard's files, and the JSON and
// event-stream API it reads and submits through, over the same JobManager the gRPC service uses.
//
//   GET /                          the dashboard (clients/web, built into the server)
//   GET /scenes/NAME.json          the server's example scenes (engine/scenes, built in)
//   GET /api/scenes                their names, as {"scenes": ["reference", ...]}
//   POST /api/session              sign in: {"token": "..."}; answers {"name", "role"} and sets
//                                  the session cookie (HttpOnly, SameSite=Strict; Secure over TLS)
//   GET /api/session               who is signed in ({"name", "role", "open"}), or 401
//   DELETE /api/session            sign out
//   GET /api/jobs                  List: ?state=RUNNING (repeatable) &label=KEY=VALUE (repeatable)
//                                  &limit=N &page_token=T; the ListResponse as JSON
//   POST /api/jobs                 Submit: {"scene": NAME or a scene object, "overrides":
//                                  ["key=value", ...], "labels": {...}, "priority": N}; the Job
//   GET /api/results               QueryResults, the lab's result database: ?range=FIELD=MIN:MAX
//                                  (repeatable; a bound may be left out) &grit=F500
//                                  (repeatable) &model_version=V ("*": all) &limit=N
//                                  &page_token=T; the QueryResultsResponse as JSON
//   GET /api/jobs/ID               the Job
//   POST /api/jobs/ID/cancel       Cancel (a submit token's own jobs); the Job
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
// With a token file, every /api route but the sign-in needs a token (Authorization: Bearer, as
// over gRPC) or a session: reads a read or submit token, POSTs a submit token (401 without one,
// 403 for a role that may not); the files and /healthz are served to anyone. A browser's POST
// from another site's page (its Origin not this Host) is refused 403.
//
// JSON is kerf's one spelling of its messages (kerf/json/message_json.h). Errors are
// {"error": "..."} with the status the gRPC code maps to (400, 401, 403, 404, 409, 429, 503,
// 500).
#pragma once

#include <optional>
#include <span>

#include "access/access.h"
#include "http/http_server.h"
#include "http/sessions.h"
#include "http/web_assets.h"
#include "service/job_manager.h"

namespace kerf::server::http {

class Gateway {
 public:
  // `assets`: the files served, the dashboard's and the scenes' (under /scenes/). `tls`: the
  // server speaks TLS, so the session cookie is marked Secure.
  Gateway(JobManager& manager, std::span<const Asset> assets, const Access& access, bool tls = false)
      : manager_(manager), assets_(assets), access_(access), tls_(tls) {}
  Gateway(JobManager& manager, std::span<const Asset> assets) : Gateway(manager, assets, kOpen) {}

  // The Server's handler.
  void handle(const Request& request, Connection& connection);

  // How long an idle event stream goes between keep-alive comments (a proxy or browser that
  // sees nothing for long may drop it).
  static constexpr int kKeepAliveMs = 15'000;

  // A time series' rows when the request names none (a plot's worth), and at most.
  static constexpr long long kDefaultTimeSeriesPoints = 1000;
  static constexpr long long kMostTimeSeriesPoints = 100'000;

 private:
  // The caller, or nothing when the request was refused (and answered 401 or 403).
  std::optional<Caller> admit(const Request& request, Connection& connection, Permission permission);
  void session(const Request& request, Connection& connection);
  void submit(const Request& request, Connection& connection, const Caller& caller);
  void scene_names(const Request& request, Connection& connection);
  void list(const Request& request, Connection& connection);
  void results(const Request& request, Connection& connection);
  void events(const Request& request, Connection& connection, const std::string& job_id);
  void recorded_snapshot(const Request& request, Connection& connection, const std::string& job_id);
  void recorded_time_series(const Request& request, Connection& connection, const std::string& job_id);

  static const Access kOpen;

  JobManager& manager_;
  std::span<const Asset> assets_;
  const Access& access_;
  bool tls_;
  Sessions sessions_;
};

}  // namespace kerf::server::http
