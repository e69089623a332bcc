#include "http/gateway.h"


#include <chrono>
#include <condition_variable>
#include <mutex>

#include "kerf/io/run_record.h"
#include "kerf/run/run_messages.h"
#include "http/gateway_access.h"
#include "http/gateway_answers.h"
#include "http/time_series_json.h"
#include "service/service_error.h"
#include "kerf/json/json_text.h"
#include "kerf/json/message_json.h"

namespace kerf::server::http {

namespace {

using Clock = std::chrono::steady_clock;

// A whole number in [low, high] from a query parameter, or kInvalidArgument naming it.
long long whole_number(const std::string& name, const std::string& text, long long low, long long high) {
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (text.empty() || used != text.size() || value < low || value > high) {
    throw ServiceError(ErrorKind::kInvalidArgument, name + " = " + text + " is not a whole number in [" +
                                                        std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  return value;
}

// Wakes the stream's thread when the feed has something new.
struct Waker final : JobFeed::Subscriber {
  std::mutex mutex;
  std::condition_variable woken_up;
  bool woken = false;
  void wake() override {
    {
      std::lock_guard lock(mutex);
      woken = true;
    }
    woken_up.notify_one();
  }
};

const char* event_name(const kerf::v1::WatchEvent& event) {
  switch (event.event_case()) {
    case kerf::v1::WatchEvent::kJob: return "job";
    case kerf::v1::WatchEvent::kProgress: return "progress";
    case kerf::v1::WatchEvent::kSnapshot: return "snapshot";
    case kerf::v1::WatchEvent::kResult: return "result";
    case kerf::v1::WatchEvent::EVENT_NOT_SET: break;
  }
  return "unknown";
}

// The message inside the event (the stream names its kind: event_name).
const google::protobuf::Message& payload(const kerf::v1::WatchEvent& event) {
  switch (event.event_case()) {
    case kerf::v1::WatchEvent::kProgress: return event.progress();
    case kerf::v1::WatchEvent::kSnapshot: return event.snapshot();
    case kerf::v1::WatchEvent::kResult: return event.result();
    default: return event.job();
  }
}

std::string sse(std::string_view event, std::string_view json) {
  std::string out = "event: ";
  out.append(event).append("\ndata: ").append(json).append("\n\n");
  return out;
}

}  // namespace

const Access Gateway::kOpen;

namespace {

void not_allowed(Connection& connection, const Request& request, std::string_view allow) {
  send_error(connection, request, 405,
             request.method + " is not served at " + echoed(request.path) + " (" + std::string(allow) + ")",
             {{"Allow", std::string(allow)}});
}

bool is_read(const Request& request) { return request.method == "GET" || request.method == "HEAD"; }

}  // namespace

std::optional<Caller> Gateway::admit(const Request& request, Connection& connection, Permission permission) {
  AccessDecision decision = decide_http(request, access_, sessions_, permission);
  if (decision.refusal == Refusal::kNone) return std::move(decision.caller);
  if (decision.refusal == Refusal::kForbidden) {
    send_error(connection, request, 403, decision.message);
  } else {
    send_error(connection, request, 401, decision.message, {{"WWW-Authenticate", "Bearer"}});
  }
  return std::nullopt;
}

void Gateway::handle(const Request& request, Connection& connection) {
  const std::string& path = request.path;
  if (path == "/healthz") {
    if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD");
    send_response(connection, request, 200, "text/plain; charset=utf-8", "ok\n");
    return;
  }
  // A browser sends its cookies with a POST from any page; SameSite=Strict keeps them off
  // another site's, and this refuses one whose Origin says it came from elsewhere.
  if (!is_read(request) && !same_origin(request)) {
    send_error(connection, request, 403, "a request from another site's page is refused");
    return;
  }
  if (path == "/api/session" || path == "/api/session/") {
    session(request, connection);
    return;
  }
  if (path == "/api/scenes" || path == "/api/scenes/") {
    if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD");
    if (admit(request, connection, Permission::kRead)) scene_names(request, connection);
    return;
  }
  const std::string_view api = "/api/jobs";
  if (path == api || path == "/api/jobs/") {
    if (request.method == "POST") {
      if (const std::optional<Caller> caller = admit(request, connection, Permission::kSubmit)) {
        submit(request, connection, *caller);
      }
      return;
    }
    if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD, POST");
    if (admit(request, connection, Permission::kRead)) list(request, connection);
    return;
  }
  if (path == "/api/results" || path == "/api/results/") {
    if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD");
    if (admit(request, connection, Permission::kRead)) results(request, connection);
    return;
  }
  if (path.rfind("/api/jobs/", 0) == 0) {
    const std::string rest = path.substr(api.size() + 1);
    const std::size_t slash = rest.find('/');
    const std::string job_id = rest.substr(0, slash);
    const std::string what = slash == std::string::npos ? "" : rest.substr(slash + 1);
    if (what == "cancel") {
      if (request.method != "POST") return not_allowed(connection, request, "POST");
      if (const std::optional<Caller> caller = admit(request, connection, Permission::kSubmit)) {
        guarded(connection, request,
                [&] { send_json(connection, request, 200, to_json(manager_.cancel(job_id, *caller))); });
      }
      return;
    }
    if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD");
    if (!admit(request, connection, Permission::kRead)) return;
    if (what.empty()) {
      guarded(connection, request, [&] { send_json(connection, request, 200, to_json(manager_.get(job_id))); });
    } else if (what == "result") {
      guarded(connection, request, [&] {
        const kerf::v1::ResultResponse answer = manager_.result(job_id);
        const kerf::v1::JobState::Value state = answer.job().state();
        if (state != kerf::v1::JobState::SUCCEEDED && state != kerf::v1::JobState::FAILED &&
            state != kerf::v1::JobState::CANCELLED) {
          send_error(connection, request, 409,
                     "job '" + job_id + "' is " + kerf::v1::JobState::Value_Name(state) + ": it has no result yet");
          return;
        }
        send_json(connection, request, 200, to_json(answer));
      });
    } else if (what == "events") {
      events(request, connection, job_id);
    } else if (what == "snapshot") {
      guarded(connection, request, [&] { recorded_snapshot(request, connection, job_id); });
    } else if (what == "time_series") {
      guarded(connection, request, [&] { recorded_time_series(request, connection, job_id); });
    } else {
      send_error(connection, request, 404, "no such resource: " + path);
    }
    return;
  }
  if (!is_read(request)) return not_allowed(connection, request, "GET, HEAD");
  const std::string_view file = path == "/" ? std::string_view("/index.html") : std::string_view(path);
  for (const Asset& asset : assets_) {
    if (asset.path == file) {
      send_response(connection, request, 200, asset.content_type, asset.body);
      return;
    }
  }
  send_error(connection, request, 404, "no such resource: " + path);
}

void Gateway::list(const Request& request, Connection& connection) {
  guarded(connection, request, [&] {
    kerf::v1::ListRequest list;
    for (const std::string& state : request.query_values("state")) {
      kerf::v1::JobState::Value value;
      if (!kerf::v1::JobState::Value_Parse(state, &value)) {
        throw ServiceError(ErrorKind::kInvalidArgument,
                           "state = " + state + " is not a job state: QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED");
      }
      list.add_states(value);
    }
    for (const std::string& label : request.query_values("label")) {
      const std::size_t eq = label.find('=');
      if (eq == std::string::npos || eq == 0) {
        throw ServiceError(ErrorKind::kInvalidArgument, "label = " + label + " is not KEY=VALUE");
      }
      (*list.mutable_labels())[label.substr(0, eq)] = label.substr(eq + 1);
    }
    for (const std::string& limit : request.query_values("limit")) {
      list.set_limit(static_cast<int>(whole_number("limit", limit, 0, 1'000'000)));
    }
    for (const std::string& token : request.query_values("page_token")) list.set_page_token(token);
    send_json(connection, request, 200, to_json(manager_.list(list)));
  });
}

namespace {

// "FIELD=MIN:MAX" (either bound may be left out: "FIELD=5:", "FIELD=:20"), as `kerf query --range`.
kerf::v1::Range parse_range(const std::string& text) {
  const auto refuse = [&] {
    return ServiceError(ErrorKind::kInvalidArgument,
                        "range = " + text + " is not FIELD=MIN:MAX (a bound may be left out, as in FIELD=5:)");
  };
  const std::size_t eq = text.find('=');
  const std::size_t colon = eq == std::string::npos ? eq : text.find(':', eq);
  if (eq == std::string::npos || eq == 0 || colon == std::string::npos) throw refuse();
  kerf::v1::Range range;
  range.set_field(text.substr(0, eq));
  const auto bound = [&](const std::string& number, auto set) {
    if (number.empty()) return;
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(number, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != number.size()) throw refuse();
    set(value);
  };
  bound(text.substr(eq + 1, colon - eq - 1), [&](double v) { range.set_min(v); });
  bound(text.substr(colon + 1), [&](double v) { range.set_max(v); });
  return range;
}

}  // namespace

void Gateway::results(const Request& request, Connection& connection) {
  guarded(connection, request, [&] {
    kerf::v1::QueryResultsRequest query;
    for (const std::string& range : request.query_values("range")) *query.add_ranges() = parse_range(range);
    for (const std::string& grit : request.query_values("grit")) query.add_grits(grit);
    for (const std::string& version : request.query_values("model_version")) query.set_model_version(version);
    for (const std::string& limit : request.query_values("limit")) {
      query.set_limit(static_cast<int>(whole_number("limit", limit, 0, 1'000'000)));
    }
    for (const std::string& token : request.query_values("page_token")) query.set_page_token(token);
    send_json(connection, request, 200, to_json(manager_.query(query)));
  });
}

void Gateway::recorded_snapshot(const Request& request, Connection& connection, const std::string& job_id) {
  const std::string path = manager_.artifact_path(job_id);  // a succeeded job's, or why not
  const std::vector<std::string> given = request.query_values("index");
  constexpr long long kFar = 1LL << 53;
  const long long index = given.empty() ? -1 : whole_number("index", given.back(), -kFar, kFar);
  RecordedSnapshotAt at;
  try {
    at = read_recorded_snapshot(path, index);
  } catch (const std::runtime_error& e) {
    throw ServiceError(ErrorKind::kInternal, e.what());
  }
  if (at.count == 0) {
    throw ServiceError(ErrorKind::kNotFound, "job '" + job_id +
                                                 "' recorded no snapshots (its scene's output.snapshot_interval_s is 0)");
  }
  if (!at.snapshot) {
    throw ServiceError(ErrorKind::kInvalidArgument,
                       "index = " + std::to_string(index) + " is not a snapshot of job '" + job_id + "': its record holds " +
                           std::to_string(at.count) + ", 0 to " + std::to_string(at.count - 1) + " (or -" +
                           std::to_string(at.count) + " to -1 from the end)");
  }
  const double window_m = manager_.get(job_id).scene().window().length_um() * 1e-6;
  nlohmann::ordered_json answer = {{"index", at.index}, {"count", at.count}};
  answer["snapshot"] = message_json(to_message(*at.snapshot, window_m));
  send_json(connection, request, 200, json_text(answer));
}

void Gateway::recorded_time_series(const Request& request, Connection& connection, const std::string& job_id) {
  const std::string path = manager_.artifact_path(job_id);  // a succeeded job's, or why not
  const std::vector<std::string> given = request.query_values("max_points");
  const long long max_points =
      given.empty() ? kDefaultTimeSeriesPoints : whole_number("max_points", given.back(), 2, kMostTimeSeriesPoints);
  RecordedTimeSeries series;
  try {
    series = read_recorded_time_series(path, max_points);
  } catch (const std::runtime_error& e) {
    throw ServiceError(ErrorKind::kInternal, e.what());
  }
  send_json(connection, request, 200, time_series_json(series));
}

void Gateway::events(const Request& request, Connection& connection, const std::string& job_id) {
  std::shared_ptr<JobFeed> feed;
  bool found = false;
  guarded(connection, request, [&] {
    feed = manager_.feed(job_id);
    found = true;
  });
  if (!found) return;  // answered with the error
  if (request.method != "HEAD" && !connection.begin_stream()) {
    // Streams last as long as their jobs: capped apart, so that they never take every
    // connection and a page load always gets through.
    send_error(connection, request, 503, "too many event streams are open: try again shortly",
               {{"Retry-After", "5"}});
    return;
  }
  if (!connection.write(response_head(200, "text/event-stream", -1))) return;
  if (request.method == "HEAD") return;

  auto waker = std::make_shared<Waker>();
  feed->subscribe(waker);
  JobFeed::Cursor cursor;
  const std::vector<std::string> snapshots = request.query_values("snapshots");
  cursor.skip_snapshots = !snapshots.empty() && snapshots.back() == "0";
  // A browser's EventSource reconnects when a stream ends: `end` and `closed` tell the page
  // not to (it closes its EventSource on them).
  Clock::time_point last_write = Clock::now();
  while (!connection.broken()) {
    {
      std::lock_guard lock(waker->mutex);
      waker->woken = false;  // before next(): a publish after it wakes the wait below
    }
    kerf::v1::WatchEvent event;
    const JobFeed::Next next = feed->next(cursor, event);
    if (next == JobFeed::Next::kEvent) {
      connection.write(sse(event_name(event), to_json(payload(event))));
      last_write = Clock::now();
      continue;
    }
    if (next == JobFeed::Next::kEnd) {
      connection.write(sse("end", "{}"));
      break;
    }
    if (next == JobFeed::Next::kClosed || connection.stopping()) {
      connection.write(sse("closed", "{}"));
      break;
    }
    std::unique_lock lock(waker->mutex);
    // A short wait, so that a stopping server is seen within it even without a publish.
    waker->woken_up.wait_for(lock, std::chrono::milliseconds(250), [&] { return waker->woken; });
    lock.unlock();
    if (Clock::now() - last_write > std::chrono::milliseconds(kKeepAliveMs)) {
      connection.write(": keep-alive\n\n");
      last_write = Clock::now();
    }
  }
  feed->unsubscribe(waker.get());
}

}  // namespace kerf::server::http
