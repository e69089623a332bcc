// The server's SQLite store: the file it makes (WAL, schema version), what survives a reopen,
// the job queue's order and filters, the result cache's rules (a failed run is kept but never
// served and never replaces a success), QueryResults' ranges, and writers on many threads.
#include <gtest/gtest.h>
#include <google/protobuf/util/message_differencer.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "kerf/json/message_json.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "store/page_token.h"
#include "store/store.h"
#include "../spec/choices_as_text.h"

namespace kerf::store {
namespace {

namespace v1 = kerf::v1;
using google::protobuf::util::MessageDifferencer;

// A database file of its own for each test, removed with its WAL and shared-memory files.
class TempDb {
 public:
  TempDb() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = ::testing::TempDir() + "kerf_store_" + info->test_suite_name() + "_" + info->name() + "_" +
            std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".sqlite";
    remove_files();
  }
  ~TempDb() { remove_files(); }
  const std::string& path() const { return path_; }

 private:
  void remove_files() const {
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::remove((path_ + suffix).c_str());
  }
  std::string path_;
};

// A second connection, as another process would open the file.
class RawDb {
 public:
  explicit RawDb(const std::string& path) { EXPECT_EQ(sqlite3_open(path.c_str(), &db_), SQLITE_OK); }
  ~RawDb() { sqlite3_close(db_); }
  std::string text(const std::string& sql) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db_, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sqlite3_errmsg(db_);
    std::string out;
    if (sqlite3_step(s) == SQLITE_ROW) out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
    sqlite3_finalize(s);
    return out;
  }
  void exec(const std::string& sql) {
    EXPECT_EQ(sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db_);
  }

 private:
  sqlite3* db_ = nullptr;
};

template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

// "prefix" followed by the numbers, '-' between them: built by append() because g++ 12 warns
// falsely (-Wrestrict) on "literal" + std::to_string(...) chains.
std::string numbered(std::string prefix, int a, int b = -1) {
  prefix.append(std::to_string(a));
  if (b >= 0) prefix.append("-").append(std::to_string(b));
  return prefix;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

v1::Job make_job(const std::string& id, int priority = 0, v1::JobState::Value state = v1::JobState::QUEUED,
                 std::map<std::string, std::string> labels = {}) {
  v1::Job job;
  job.set_job_id(id);
  job.set_hash("hash-of-" + id);
  job.set_model_version("m1");
  job.set_state(state);
  job.set_priority(priority);
  for (const auto& [k, v] : labels) (*job.mutable_labels())[k] = v;
  job.set_submitted_unix_s(1.7e9);
  *job.mutable_scene() = resolve_defaults(v1::Scene());
  return job;
}

template <class Jobs>
std::vector<std::string> ids(const Jobs& jobs) {
  std::vector<std::string> out;
  for (const v1::Job& j : jobs) out.push_back(j.job_id());
  return out;
}

std::vector<std::string> ids(const v1::ListResponse& page) { return ids(page.jobs()); }

// Every page of a paged call (List, QueryResults), followed to the end: `page_of(request)`
// answers one, `keys_of(page)` names its items, of which there are at most `largest` a page.
// The token each page ended with goes to `tokens`.
template <class Request, class PageOf, class KeysOf>
std::vector<std::string> follow_pages(Request request, int largest, PageOf page_of, KeysOf keys_of,
                                      std::vector<std::string>& tokens) {
  std::vector<std::string> out;
  for (int guard = 0; guard < 100; ++guard) {
    const auto page = page_of(request);
    const std::vector<std::string> keys = keys_of(page);
    EXPECT_LE(static_cast<int>(keys.size()), largest);
    out.insert(out.end(), keys.begin(), keys.end());
    tokens.push_back(page.next_page_token());
    if (page.next_page_token().empty()) break;
    request.set_page_token(page.next_page_token());
  }
  return out;
}

std::vector<std::string> hashes(const v1::QueryResultsResponse& page) {
  std::vector<std::string> out;
  for (const v1::ResultRow& r : page.rows()) out.push_back(r.hash());
  return out;
}

ResultRecord make_result(const std::string& hash, const std::vector<std::string>& overrides = {},
                         double removal_rate = 1e-9, double finished = 1.7e9, const std::string& version = "m1") {
  ResultRecord r;
  r.hash = hash;
  r.model_version = version;
  r.job_id = "job-" + hash;
  v1::Scene scene;
  for (const std::string& o : overrides) apply_override(scene, o);
  r.scene = resolve_defaults(scene);
  r.result.set_removal_rate_m_per_s(removal_rate);
  r.result.set_removal_rate_stderr_m_per_s(removal_rate / 10);
  r.result.set_rz_m(2e-6);
  r.result.set_preston_m2_per_n(1e-13);
  r.result.set_sim_time_s(r.scene.run().sim_time_s());
  r.result.set_steps(123456);
  r.result.set_wall_s(12.5);
  r.result.set_removal_events(42);
  r.result.set_state_digest("digest-" + hash);
  r.result.set_stop_reason("sim_time");
  r.result.set_energy_relative_residual(1e-7);
  r.result.set_median_crack_depth_mean_m(3e-6);
  r.result.set_median_crack_depth_max_m(7e-6);
  r.result.set_removal_cascades(17);
  r.result.add_warnings("a warning");
  r.artifact_path = "/data/" + hash + ".h5";
  r.artifact_bytes = 987654321;
  r.host = "worker-1";
  r.started_unix_s = finished - 20;
  r.finished_unix_s = finished;
  return r;
}

v1::Range range(const std::string& field, std::optional<double> min, std::optional<double> max) {
  v1::Range r;
  r.set_field(field);
  if (min) r.set_min(*min);
  if (max) r.set_max(*max);
  return r;
}

// --- The file ---

TEST(StoreFile, FreshFileIsWalAtTheCurrentSchemaVersion) {
  TempDb db;
  Store store(db.path());
  EXPECT_EQ(store.schema_version(), Store::kSchemaVersion);
  EXPECT_EQ(Store::kSchemaVersion, 3);
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "wal");  // WAL is a property of the file
  EXPECT_EQ(raw.text("PRAGMA user_version"), "3");
  EXPECT_EQ(store.sync(), Store::Sync::kFull);  // a connection's own setting: FULL unless asked
  EXPECT_EQ(Store(db.path(), Store::Sync::kNormal).sync(), Store::Sync::kNormal);
  EXPECT_EQ(raw.text("SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name IN ('jobs', 'results')"), "2");
  EXPECT_EQ(raw.text("SELECT tbl_name FROM sqlite_master WHERE type = 'index' AND name = 'jobs_by_state'"), "jobs");
}

TEST(StoreFile, ReopenKeepsJobsAndResults) {
  TempDb db;
  {
    Store store(db.path());
    store.insert_job(make_job("a", 0, v1::JobState::QUEUED, {{"who", "ana"}}));
    store.put_result(make_result("h1"));
  }
  Store again(db.path());
  EXPECT_EQ(again.schema_version(), Store::kSchemaVersion);
  const std::optional<v1::Job> job = again.job("a");
  ASSERT_TRUE(job.has_value());
  EXPECT_TRUE(MessageDifferencer::Equals(*job, make_job("a", 0, v1::JobState::QUEUED, {{"who", "ana"}})));
  EXPECT_TRUE(again.cached_result("h1").has_value());
  // Submission order goes on where it stopped.
  again.insert_job(make_job("b"));
  EXPECT_EQ(ids(again.jobs_in_states({v1::JobState::QUEUED})), (std::vector<std::string>{"a", "b"}));
}

// Jobs and results stored while the scene's choices were text read back with their choices: a
// queued gear5 job must not run with velocity_verlet.
TEST(StoreFile, JobsAndScenesStoredWhileTheChoicesWereTextKeepThem) {
  TempDb db;
  v1::Job job = make_job("a");
  job.mutable_scene()->mutable_numerics()->set_integrator(v1::Numerics::Integrator::gear5);
  ResultRecord result = make_result("h1", {"numerics.integrator=gear5", "run.warmup=fixed"});
  Store store(db.path());
  store.insert_job(job);
  store.put_result(result);
  auto hex = [](google::protobuf::Message& m) {
    kerf::test_support::write_choices_as_text(m);
    std::string out;
    for (const unsigned char c : m.SerializeAsString()) {
      out.push_back("0123456789abcdef"[c >> 4]);
      out.push_back("0123456789abcdef"[c & 15]);
    }
    return out;
  };
  v1::Job old_job = job;
  v1::Scene old_scene = result.scene;
  RawDb raw(db.path());
  raw.exec("UPDATE jobs SET job = X'" + hex(old_job) + "' WHERE job_id = 'a'");
  raw.exec("UPDATE results SET scene = X'" + hex(old_scene) + "' WHERE hash = 'h1'");
  ASSERT_FALSE(old_scene.numerics().has_integrator());  // what the bytes hold is no enum

  const std::optional<v1::Job> read_job = store.job("a");
  ASSERT_TRUE(read_job.has_value());
  EXPECT_EQ(read_job->scene().numerics().integrator(), v1::Numerics::Integrator::gear5);
  EXPECT_TRUE(MessageDifferencer::Equals(*read_job, job));
  const std::optional<ResultRecord> read_result = store.stored_result("h1");
  ASSERT_TRUE(read_result.has_value());
  EXPECT_EQ(read_result->scene.run().warmup(), v1::Run::Warmup::fixed);
  EXPECT_TRUE(MessageDifferencer::Equals(read_result->scene, result.scene));
}

TEST(StoreFile, NewerSchemaIsRefusedAndLeftAlone) {
  TempDb db;
  {
    RawDb raw(db.path());
    raw.exec("CREATE TABLE future (x); PRAGMA user_version = 99");
  }
  const std::string message = message_of<StoreError>([&] { Store store(db.path()); });
  EXPECT_TRUE(contains(message, db.path())) << message;
  EXPECT_TRUE(contains(message, "99")) << message;
  EXPECT_TRUE(contains(message, "(" + std::to_string(Store::kSchemaVersion) + ")")) << message;
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("PRAGMA user_version"), "99");
  EXPECT_EQ(raw.text("PRAGMA journal_mode"), "delete");  // not switched to WAL before refusing
}

TEST(StoreFile, NotADatabaseNamesTheFile) {
  TempDb db;
  std::ofstream(db.path()) << "this is not an SQLite database, but it is long enough to have a header......\n";
  const std::string message = message_of<StoreError>([&] { Store store(db.path()); });
  EXPECT_TRUE(contains(message, db.path())) << message;
  EXPECT_TRUE(contains(message, "not a database")) << message;  // SQLite's own words
}

TEST(StoreFile, UnopenablePathNamesTheFile) {
  const std::string path = ::testing::TempDir() + "no/such/dir/kerf.sqlite";
  const std::string message = message_of<StoreError>([&] { Store store(path); });
  EXPECT_TRUE(contains(message, path)) << message;
}

// --- Jobs ---

TEST(StoreJobs, InsertGetUpdateWithLabels) {
  TempDb db;
  Store store(db.path());
  const v1::Job job = make_job("j1", 5, v1::JobState::QUEUED, {{"study", "speed"}, {"who", "ana"}});
  store.insert_job(job);
  std::optional<v1::Job> read = store.job("j1");
  ASSERT_TRUE(read.has_value());
  EXPECT_TRUE(MessageDifferencer::Equals(*read, job)) << read->DebugString();
  EXPECT_FALSE(store.job("nope").has_value());

  v1::Job running = job;
  running.set_state(v1::JobState::RUNNING);
  running.set_started_unix_s(1.7e9 + 3);
  running.set_attempts(1);
  running.mutable_progress()->set_steps(1000);
  running.mutable_labels()->erase("who");
  (*running.mutable_labels())["study"] = "pressure";
  store.update_job(running);
  read = store.job("j1");
  ASSERT_TRUE(read.has_value());
  EXPECT_TRUE(MessageDifferencer::Equals(*read, running)) << read->DebugString();

  // The label filter follows the update: the old labels are gone.
  v1::ListRequest by_old;
  (*by_old.mutable_labels())["who"] = "ana";
  EXPECT_TRUE(store.list_jobs(by_old).jobs().empty());
  v1::ListRequest by_new;
  (*by_new.mutable_labels())["study"] = "pressure";
  EXPECT_EQ(ids(store.list_jobs(by_new)), (std::vector<std::string>{"j1"}));
  EXPECT_TRUE(store.jobs_in_states({v1::JobState::QUEUED}).empty());
  EXPECT_EQ(ids(store.jobs_in_states({v1::JobState::RUNNING})), (std::vector<std::string>{"j1"}));
}

TEST(StoreJobs, DuplicateInsertAndUnknownUpdateAreErrors) {
  TempDb db;
  Store store(db.path());
  store.insert_job(make_job("j1", 0, v1::JobState::QUEUED, {{"a", "1"}}));
  std::string message = message_of<StoreError>([&] { store.insert_job(make_job("j1", 9)); });
  EXPECT_TRUE(contains(message, "j1")) << message;
  EXPECT_TRUE(contains(message, db.path())) << message;
  EXPECT_EQ(store.job("j1")->priority(), 0);  // the first one stays, labels included
  v1::ListRequest by_label;
  (*by_label.mutable_labels())["a"] = "1";
  EXPECT_EQ(store.list_jobs(by_label).jobs_size(), 1);

  message = message_of<StoreError>([&] { store.update_job(make_job("ghost")); });
  EXPECT_TRUE(contains(message, "ghost")) << message;
  EXPECT_FALSE(store.job("ghost").has_value());
}

TEST(StoreJobs, QueueOrderIsPriorityThenSubmission) {
  TempDb db;
  Store store(db.path());
  store.insert_job(make_job("low-1", 0));
  store.insert_job(make_job("high-1", 10));
  store.insert_job(make_job("running", 50, v1::JobState::RUNNING));
  store.insert_job(make_job("low-2", 0));
  store.insert_job(make_job("mid", 5));
  store.insert_job(make_job("high-2", 10));
  store.insert_job(make_job("negative", -3));
  store.insert_job(make_job("done", 99, v1::JobState::SUCCEEDED));
  EXPECT_EQ(ids(store.jobs_in_states({v1::JobState::QUEUED})),
            (std::vector<std::string>{"high-1", "high-2", "mid", "low-1", "low-2", "negative"}));
  EXPECT_EQ(ids(store.jobs_in_states({v1::JobState::QUEUED, v1::JobState::RUNNING})),
            (std::vector<std::string>{"running", "high-1", "high-2", "mid", "low-1", "low-2", "negative"}));
  EXPECT_TRUE(store.jobs_in_states({}).empty());
  EXPECT_TRUE(store.jobs_in_states({v1::JobState::CANCELLED}).empty());

  // A change of priority reorders; the submission order is kept.
  v1::Job low1 = *store.job("low-1");
  low1.set_priority(10);
  store.update_job(low1);
  EXPECT_EQ(ids(store.jobs_in_states({v1::JobState::QUEUED})),
            (std::vector<std::string>{"low-1", "high-1", "high-2", "mid", "low-2", "negative"}));
}

TEST(StoreJobs, ListFiltersByStateAndEveryLabelNewestFirst) {
  TempDb db;
  Store store(db.path());
  store.insert_job(make_job("a", 0, v1::JobState::SUCCEEDED, {{"study", "speed"}, {"who", "ana"}}));
  store.insert_job(make_job("b", 9, v1::JobState::QUEUED, {{"study", "speed"}, {"who", "bo"}}));
  store.insert_job(make_job("c", 0, v1::JobState::FAILED, {{"study", "pressure"}, {"who", "ana"}}));
  store.insert_job(make_job("d", 0, v1::JobState::QUEUED));

  EXPECT_EQ(ids(store.list_jobs({})), (std::vector<std::string>{"d", "c", "b", "a"}));
  v1::ListRequest done;
  done.add_states(v1::JobState::SUCCEEDED);
  done.add_states(v1::JobState::FAILED);
  EXPECT_EQ(ids(store.list_jobs(done)), (std::vector<std::string>{"c", "a"}));

  v1::ListRequest ana;
  (*ana.mutable_labels())["who"] = "ana";
  EXPECT_EQ(ids(store.list_jobs(ana)), (std::vector<std::string>{"c", "a"}));
  (*ana.mutable_labels())["study"] = "speed";  // both must match
  EXPECT_EQ(ids(store.list_jobs(ana)), (std::vector<std::string>{"a"}));
  ana.add_states(v1::JobState::QUEUED);
  EXPECT_TRUE(store.list_jobs(ana).jobs().empty());

  v1::ListRequest wrong_value;
  (*wrong_value.mutable_labels())["who"] = "nobody";
  EXPECT_TRUE(store.list_jobs(wrong_value).jobs().empty());

  v1::ListRequest two;
  two.set_limit(2);
  EXPECT_EQ(ids(store.list_jobs(two)), (std::vector<std::string>{"d", "c"}));
}

TEST(StoreJobs, ListLimitDefaultsTo100AndIsCappedByThePageSize) {
  TempDb db;
  Store store(db.path());
  for (int k = 0; k < 120; ++k) store.insert_job(make_job(numbered("j", k)));
  const v1::ListResponse page = store.list_jobs({});
  ASSERT_EQ(page.jobs_size(), 100);
  EXPECT_EQ(page.jobs(0).job_id(), "j119");
  EXPECT_EQ(page.jobs(99).job_id(), "j20");
  EXPECT_FALSE(page.next_page_token().empty());  // twenty more
  v1::ListRequest all;
  all.set_limit(1000);
  EXPECT_EQ(store.list_jobs(all).jobs_size(), 120);
  EXPECT_TRUE(store.list_jobs(all).next_page_token().empty());
  EXPECT_EQ(store.list_jobs(all, 50).jobs_size(), 50);  // the server's page size wins
}

// Every page of a List (at most `limit` jobs, `max_rows` the page size), followed to the end;
// the token each page ended with in `tokens`.
std::vector<std::string> all_job_pages(Store& store, const v1::ListRequest& request, int max_rows,
                                       std::vector<std::string>& tokens) {
  const int largest = std::min(request.limit() > 0 ? request.limit() : 100, max_rows);
  return follow_pages(
      request, largest, [&](const v1::ListRequest& r) { return store.list_jobs(r, max_rows); },
      [](const v1::ListResponse& page) { return ids(page); }, tokens);
}

TEST(StoreJobs, ListPagesFollowOneAnotherToTheEndWithoutRepeatsOrGaps) {
  TempDb db;
  Store store(db.path());
  // Seven jobs, four of them done; the filter holds across pages.
  const v1::JobState::Value states[] = {v1::JobState::SUCCEEDED, v1::JobState::QUEUED, v1::JobState::FAILED,
                                        v1::JobState::SUCCEEDED, v1::JobState::RUNNING, v1::JobState::CANCELLED,
                                        v1::JobState::SUCCEEDED};
  for (int k = 0; k < 7; ++k) store.insert_job(make_job(numbered("j", k), 0, states[k]));
  v1::ListRequest every;
  const std::vector<std::string> whole = {"j6", "j5", "j4", "j3", "j2", "j1", "j0"};
  ASSERT_EQ(ids(store.list_jobs(every)), whole);
  for (int page_size : {1, 2, 3, 6, 7, 1000}) {
    std::vector<std::string> tokens;
    EXPECT_EQ(all_job_pages(store, every, page_size, tokens), whole) << page_size;
    EXPECT_EQ(tokens.size(), (whole.size() + page_size - 1) / page_size) << page_size;
    EXPECT_TRUE(tokens.back().empty());
  }
  v1::ListRequest done;
  done.add_states(v1::JobState::SUCCEEDED);
  done.add_states(v1::JobState::FAILED);
  done.set_limit(2);
  std::vector<std::string> tokens;
  EXPECT_EQ(all_job_pages(store, done, 1000, tokens), (std::vector<std::string>{"j6", "j3", "j2", "j0"}));
  EXPECT_EQ(tokens.size(), 2u);
}

// A page ends at its byte budget as well as its rows, with one row at least, and the pages
// still follow one another to the end.
TEST(StoreJobs, AListPageEndsAtItsByteBudgetAndThePagesStillCoverEveryJob) {
  TempDb db;
  Store store(db.path());
  for (int k = 0; k < 5; ++k) store.insert_job(make_job(numbered("j", k)));
  const std::size_t one_job = store.list_jobs({}).jobs(0).ByteSizeLong();
  v1::ListRequest request;
  std::vector<std::string> seen;
  for (int pages = 1;; ++pages) {
    ASSERT_LE(pages, 5);
    const v1::ListResponse page = store.list_jobs(request, 1000, 2 * one_job);  // two jobs' worth
    EXPECT_LE(page.jobs_size(), 2);
    EXPECT_GE(page.jobs_size(), 1);
    for (const v1::Job& job : page.jobs()) seen.push_back(job.job_id());
    if (page.next_page_token().empty()) break;
    request.set_page_token(page.next_page_token());
  }
  EXPECT_EQ(seen, (std::vector<std::string>{"j4", "j3", "j2", "j1", "j0"}));
  EXPECT_EQ(store.list_jobs({}, 1000, 1).jobs_size(), 1);  // a budget below one job: one a page
}

TEST(StoreJobs, AJobSubmittedBetweenPagesNeitherRepeatsNorShiftsTheRest) {
  TempDb db;
  Store store(db.path());
  for (int k = 0; k < 4; ++k) store.insert_job(make_job(numbered("j", k)));
  v1::ListRequest request;
  request.set_limit(2);
  const v1::ListResponse first = store.list_jobs(request);
  EXPECT_EQ(ids(first), (std::vector<std::string>{"j3", "j2"}));
  store.insert_job(make_job("newest"));  // would be first now
  request.set_page_token(first.next_page_token());
  const v1::ListResponse second = store.list_jobs(request);
  EXPECT_EQ(ids(second), (std::vector<std::string>{"j1", "j0"}));
  EXPECT_TRUE(second.next_page_token().empty());
}

TEST(StoreJobs, AListTokenThisServerDidNotGiveIsRefusedByName) {
  TempDb db;
  Store store(db.path());
  for (int k = 0; k < 3; ++k) store.insert_job(make_job(numbered("j", k)));
  v1::ListRequest one;
  one.set_limit(1);
  const std::string good = store.list_jobs(one).next_page_token();
  ASSERT_EQ(good.rfind("j1.", 0), 0u) << good;
  // A results token is not a jobs token; nor is a second spelling of a good one.
  const std::string results_token = encode_page_token({1.7e9, "s5"});
  for (const std::string& bad : std::vector<std::string>{"next", "j1.", "j1.x", "j1.-3", "j1.03", "j2.3",
                                                         "j1." + std::string(19, '9'), results_token}) {
    v1::ListRequest request;
    request.set_page_token(bad);
    const std::string message = message_of<QueryError>([&] { store.list_jobs(request); });
    EXPECT_NE(message.find("page_token '" + bad + "'"), std::string::npos) << message;
  }
  for (std::int64_t seq : {std::int64_t{0}, std::int64_t{7}, std::int64_t{999999999999999999}}) {
    EXPECT_EQ(decode_job_page_token(encode_job_page_token(seq)), seq);
  }
}

// A schema-1 database: its result BLOBs held 13 fields of the result and, in field 14, the
// whole of kerf-sim's JSON, also in result_json. Schema 2 reads each result back from that
// JSON, as one message with every field, and keeps the row's hash, so the cache still answers.
TEST(StoreFile, SchemaOneResultsBecomeOneMessageAndKeepTheirCacheKey) {
  TempDb db;
  const ResultRecord r = make_result("h-old", {"wire.speed_m_per_s=12.5"});
  {
    Store store(db.path());
    store.put_result(r);
  }
  // What a schema-1 server wrote: fields 1-13, then field 14 (a length-delimited string, tag
  // 14 << 3 | 2) holding the JSON; an older kerf-sim's JSON may carry keys this one dropped.
  const std::string old_json = R"({"removal_rate_m_per_s":1e-09,"steps":123456,"state_digest":"d-old",)"
                               R"("removal_cascades":9,"warnings":["w"],"error":null,"grain_count":40,)"
                               R"("removal_rate_relative_error":null,"scene":{"seed":3}})";
  kerf::v1::RunResult thirteen;
  thirteen.set_removal_rate_m_per_s(1e-9);
  thirteen.set_steps(123456);
  thirteen.set_state_digest("d-old");
  std::string blob = thirteen.SerializeAsString();
  blob.push_back(static_cast<char>(14 << 3 | 2));
  for (std::size_t n = old_json.size(); ; n >>= 7) {  // the length as a varint
    blob.push_back(static_cast<char>((n & 0x7f) | (n >= 0x80 ? 0x80 : 0)));
    if (n < 0x80) break;
  }
  blob += old_json;
  {
    RawDb raw(db.path());
    sqlite3* handle = nullptr;
    ASSERT_EQ(sqlite3_open(db.path().c_str(), &handle), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    ASSERT_EQ(sqlite3_prepare_v2(handle, "UPDATE results SET result = ?, result_json = ?", -1, &s, nullptr), SQLITE_OK);
    sqlite3_bind_blob(s, 1, blob.data(), static_cast<int>(blob.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(s, 2, old_json.data(), static_cast<int>(old_json.size()), SQLITE_TRANSIENT);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
    sqlite3_close(handle);
    raw.exec("PRAGMA user_version = 1");
  }
  Store store(db.path());
  EXPECT_EQ(store.schema_version(), 3);
  const std::optional<ResultRecord> back = store.cached_result("h-old");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->result.removal_rate_m_per_s(), 1e-9);
  EXPECT_EQ(back->result.steps(), 123456);
  EXPECT_EQ(back->result.removal_cascades(), 9);  // a field only the JSON had
  ASSERT_EQ(back->result.warnings_size(), 1);
  EXPECT_EQ(back->result.warnings(0), "w");
  EXPECT_FALSE(back->result.has_error());
  EXPECT_FALSE(back->result.has_removal_rate_relative_error());
  EXPECT_EQ(back->result.scene().seed(), 3u);
  EXPECT_TRUE(MessageDifferencer::Equals(back->scene, r.scene));  // the row's own scene, untouched
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("SELECT result_json FROM results"), message_json_text(back->result));
  EXPECT_EQ(raw.text("SELECT wire_speed_m_per_s FROM results"), "12.5");
}


// --- Results ---

TEST(StoreResults, RoundTripOfEveryField) {
  TempDb db;
  Store store(db.path());
  const ResultRecord r = make_result("h1", {"wire.speed_m_per_s=12.5", "grains.grit=F600", "seed=18446744073709551615"});
  store.put_result(r);
  const std::optional<ResultRecord> back = store.cached_result("h1");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->hash, r.hash);
  EXPECT_EQ(back->model_version, r.model_version);
  EXPECT_EQ(back->job_id, r.job_id);
  EXPECT_TRUE(MessageDifferencer::Equals(back->scene, r.scene));
  EXPECT_TRUE(MessageDifferencer::Equals(back->result, r.result));
  EXPECT_TRUE(back->succeeded);
  EXPECT_EQ(back->error, "");
  EXPECT_EQ(back->artifact_path, r.artifact_path);
  EXPECT_EQ(back->artifact_bytes, r.artifact_bytes);
  EXPECT_EQ(back->host, r.host);
  EXPECT_EQ(back->started_unix_s, r.started_unix_s);
  EXPECT_EQ(back->finished_unix_s, r.finished_unix_s);
  EXPECT_FALSE(store.cached_result("h2").has_value());

  // The columns hold what the row says, for other tools reading the database with SQL.
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("SELECT wire_speed_m_per_s FROM results"), "12.5");
  EXPECT_EQ(raw.text("SELECT grains_grit FROM results"), "F600");
  EXPECT_EQ(raw.text("SELECT numerics_integrator FROM results"), "velocity_verlet");
  EXPECT_EQ(raw.text("SELECT steps FROM results"), "123456");
  EXPECT_EQ(raw.text("SELECT result_json FROM results"), message_json_text(r.result));
  EXPECT_EQ(raw.text("SELECT substr(scene_json, 1, 11) FROM results"), R"({"contact":)");
}

TEST(StoreResults, FailedRunIsKeptButNeverServedNorReplacesASuccess) {
  TempDb db;
  Store store(db.path());
  ResultRecord failed = make_result("h1");
  failed.succeeded = false;
  failed.error = "unstable: energy grew by 40%";
  store.put_result(failed);
  EXPECT_FALSE(store.cached_result("h1").has_value());
  EXPECT_TRUE(store.query({}, "m1").rows().empty());
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("SELECT error FROM results WHERE hash = 'h1'"), failed.error);

  // A later failure replaces the earlier one.
  failed.error = "stopped: piece capacity";
  store.put_result(failed);
  EXPECT_EQ(raw.text("SELECT error FROM results WHERE hash = 'h1'"), failed.error);

  // A success replaces the failure...
  const ResultRecord ok = make_result("h1", {}, 2e-9);
  store.put_result(ok);
  ASSERT_TRUE(store.cached_result("h1").has_value());
  EXPECT_EQ(store.cached_result("h1")->result.removal_rate_m_per_s(), 2e-9);

  // ...and no failure replaces it.
  failed.error = "a rerun that failed";
  store.put_result(failed);
  ASSERT_TRUE(store.cached_result("h1").has_value());
  EXPECT_EQ(store.cached_result("h1")->job_id, ok.job_id);
  EXPECT_EQ(store.query({}, "m1").rows_size(), 1);
  EXPECT_EQ(raw.text("SELECT succeeded || ':' || error FROM results WHERE hash = 'h1'"), "1:");

  // A new success replaces the old one (a --no-cache rerun).
  store.put_result(make_result("h1", {}, 3e-9));
  EXPECT_EQ(store.cached_result("h1")->result.removal_rate_m_per_s(), 3e-9);
  EXPECT_EQ(raw.text("SELECT count(*) FROM results"), "1");
}

// A small result database: speeds 5, 10, 15, 20 m/s; F500 and F600; two model versions.
class StoreQuery : public ::testing::Test {
 protected:
  void SetUp() override {
    store_.put_result(make_result("s5", {"wire.speed_m_per_s=5", "grains.grit=F500"}, 1e-9, 100));
    store_.put_result(make_result("s10", {"wire.speed_m_per_s=10", "grains.grit=F600"}, 2e-9, 400));
    store_.put_result(make_result("s15", {"wire.speed_m_per_s=15", "grains.grit=F500", "slurry.enabled=false"}, 3e-9,
                                  300));
    store_.put_result(make_result("s20", {"wire.speed_m_per_s=20", "grains.grit=F600", "run.sim_time_s=2e-4"}, 4e-9,
                                  200));
    store_.put_result(make_result("old", {"wire.speed_m_per_s=10"}, 9e-9, 500, "m0"));
    ResultRecord failed = make_result("bad", {"wire.speed_m_per_s=10"}, 2e-9, 600);
    failed.succeeded = false;
    store_.put_result(failed);
  }

  std::vector<std::string> query(const std::vector<v1::Range>& ranges, const std::vector<std::string>& grits = {},
                                 const std::string& version = "", int limit = 0) {
    v1::QueryResultsRequest request;
    for (const v1::Range& r : ranges) *request.add_ranges() = r;
    for (const std::string& g : grits) request.add_grits(g);
    request.set_model_version(version);
    request.set_limit(limit);
    return hashes(store_.query(request, "m1"));
  }

  TempDb db_;
  Store store_{db_.path()};
};

using Hashes = std::vector<std::string>;

TEST_F(StoreQuery, NoFilterIsEverySuccessOfOwnVersionNewestFirst) {
  EXPECT_EQ(query({}), (Hashes{"s10", "s15", "s20", "s5"}));
  EXPECT_EQ(query({}, {}, "", 2), (Hashes{"s10", "s15"}));
}

// Every page of `max_rows` rows (at most `limit` each when limit > 0), followed to the end; the
// tokens each page ended with in `tokens`.
Hashes all_pages(Store& store, int max_rows, int limit, std::vector<std::string>& tokens) {
  v1::QueryResultsRequest request;
  request.set_limit(limit);
  return follow_pages(
      request, limit > 0 ? std::min(limit, max_rows) : max_rows,
      [&](const v1::QueryResultsRequest& r) { return store.query(r, "m1", max_rows); }, hashes, tokens);
}

TEST_F(StoreQuery, PagesFollowOneAnotherToTheEndWithoutRepeatsOrGaps) {
  // Three more at the same finishing time as s15: ties go in hash order, across pages too.
  for (const char* h : {"t2", "t1", "t3"}) store_.put_result(make_result(h, {}, 1e-9, 300));
  const Hashes whole = query({});
  ASSERT_EQ(whole, (Hashes{"s10", "s15", "t1", "t2", "t3", "s20", "s5"}));
  for (int max_rows : {1, 2, 3, 6, 7, 1000}) {
    std::vector<std::string> tokens;
    EXPECT_EQ(all_pages(store_, max_rows, 0, tokens), whole) << max_rows;
    const std::size_t expected_pages = (whole.size() + max_rows - 1) / max_rows;
    EXPECT_EQ(tokens.size(), expected_pages) << max_rows;  // a token exactly while rows remain
    EXPECT_TRUE(tokens.back().empty());
  }
  std::vector<std::string> tokens;
  EXPECT_EQ(all_pages(store_, 3, 2, tokens), whole);  // the smaller of limit and page size
  EXPECT_EQ(tokens.size(), 4u);
}

TEST_F(StoreQuery, APageEndsAtItsByteBudgetWithOneRowAtLeast) {
  const v1::QueryResultsResponse one = store_.query({}, "m1", 1000, 1);
  ASSERT_EQ(one.rows_size(), 1);
  EXPECT_FALSE(one.next_page_token().empty());
  v1::QueryResultsRequest next;
  next.set_page_token(one.next_page_token());
  EXPECT_EQ(store_.query(next, "m1", 1000, 1).rows(0).hash(), query({})[1]);
}

TEST_F(StoreQuery, AResultStoredBetweenPagesNeitherRepeatsNorShiftsTheRest) {
  v1::QueryResultsRequest request;
  const v1::QueryResultsResponse first = store_.query(request, "m1", 2);
  EXPECT_EQ(hashes(first), (Hashes{"s10", "s15"}));
  store_.put_result(make_result("newest", {}, 1e-9, 900));  // would be first now
  request.set_page_token(first.next_page_token());
  const v1::QueryResultsResponse second = store_.query(request, "m1", 2);
  EXPECT_EQ(hashes(second), (Hashes{"s20", "s5"}));
  EXPECT_TRUE(second.next_page_token().empty());
}

TEST_F(StoreQuery, ATokenThisServerDidNotGiveIsRefusedByName) {
  const std::string good = store_.query({}, "m1", 1).next_page_token();
  ASSERT_FALSE(good.empty());
  const std::vector<std::string> refused = {"next", "r1.zz", good.substr(0, 19), "r1.0123456789abcdeg.s5",
                                            "r2" + good.substr(2), good.substr(0, 20)};
  for (const std::string& bad : refused) {
    v1::QueryResultsRequest request;
    request.set_page_token(bad);
    const std::string message = message_of<QueryError>([&] { store_.query(request, "m1"); });
    EXPECT_NE(message.find("page_token '" + bad + "'"), std::string::npos) << message;
  }
}

TEST(PageToken, KeepsTheLastRowsKeyExactly) {
  for (double t : {0.0, 0.1 + 0.2, 1.7654321012345678e9, 5e-324, 1e300}) {
    for (const std::string& hash : std::vector<std::string>{"s5", "a.b.c", std::string(64, 'f')}) {
      const PagePosition back = decode_page_token(encode_page_token({t, hash}));
      EXPECT_EQ(std::bit_cast<std::uint64_t>(back.finished_unix_s), std::bit_cast<std::uint64_t>(t));
      EXPECT_EQ(back.hash, hash);
    }
  }
}

TEST_F(StoreQuery, ModelVersionOwnEveryOrNamed) {
  EXPECT_EQ(query({}, {}, "*"), (Hashes{"old", "s10", "s15", "s20", "s5"}));
  EXPECT_EQ(query({}, {}, "m0"), (Hashes{"old"}));
  EXPECT_EQ(query({}, {}, "m1"), query({}));
  EXPECT_TRUE(query({}, {}, "m9").empty());
}

TEST_F(StoreQuery, SceneRangesAreInclusiveAndMayBeOpen) {
  EXPECT_EQ(query({range("wire.speed_m_per_s", 10, 15)}), (Hashes{"s10", "s15"}));
  EXPECT_EQ(query({range("wire.speed_m_per_s", 10, 10)}), (Hashes{"s10"}));
  EXPECT_EQ(query({range("wire.speed_m_per_s", 10.000001, 14.999999)}), Hashes{});
  EXPECT_EQ(query({range("wire.speed_m_per_s", 15, std::nullopt)}), (Hashes{"s15", "s20"}));
  EXPECT_EQ(query({range("wire.speed_m_per_s", std::nullopt, 5)}), (Hashes{"s5"}));
  EXPECT_EQ(query({range("wire.speed_m_per_s", std::nullopt, std::nullopt)}).size(), 4u);
  EXPECT_EQ(query({range("slurry.enabled", 0, 0)}), (Hashes{"s15"}));
  EXPECT_EQ(query({range("run.sim_time_s", 1.5e-4, std::nullopt)}), (Hashes{"s20"}));
  EXPECT_EQ(query({range("grains.count", 40, 40)}).size(), 4u);
  EXPECT_EQ(query({range("seed", 2, std::nullopt)}), Hashes{});
}

TEST_F(StoreQuery, MetricRangesAndSeveralRangesTogether) {
  EXPECT_EQ(query({range("removal_rate_m_per_s", 2e-9, 3e-9)}), (Hashes{"s10", "s15"}));
  // The metric sim_time_s is its own column, apart from the scene's run.sim_time_s.
  EXPECT_EQ(query({range("sim_time_s", 2e-4, 2e-4)}), (Hashes{"s20"}));
  EXPECT_EQ(query({range("steps", 123456, 123456), range("removal_events", std::nullopt, 41)}), Hashes{});
  EXPECT_EQ(query({range("wire.speed_m_per_s", 10, std::nullopt), range("removal_rate_m_per_s", std::nullopt, 3e-9)}),
            (Hashes{"s10", "s15"}));
}

TEST_F(StoreQuery, GritsAreAnyOf) {
  EXPECT_EQ(query({}, {"F600"}), (Hashes{"s10", "s20"}));
  EXPECT_EQ(query({}, {"F500", "F600"}).size(), 4u);
  EXPECT_EQ(query({}, {"F800"}), Hashes{});
  EXPECT_EQ(query({range("wire.speed_m_per_s", 12, std::nullopt)}, {"F500"}), (Hashes{"s15"}));
}

TEST_F(StoreQuery, RowsCarryTheStoredRecord) {
  v1::QueryResultsRequest request;
  *request.add_ranges() = range("wire.speed_m_per_s", 20, 20);
  const v1::QueryResultsResponse page = store_.query(request, "m1");
  const auto& rows = page.rows();
  ASSERT_EQ(rows.size(), 1);
  EXPECT_TRUE(page.next_page_token().empty());
  const ResultRecord expected = make_result("s20", {"wire.speed_m_per_s=20", "grains.grit=F600", "run.sim_time_s=2e-4"},
                                            4e-9, 200);
  EXPECT_EQ(rows[0].hash(), "s20");
  EXPECT_EQ(rows[0].model_version(), "m1");
  EXPECT_EQ(rows[0].job_id(), expected.job_id);
  EXPECT_TRUE(MessageDifferencer::Equals(rows[0].scene(), expected.scene));
  EXPECT_TRUE(MessageDifferencer::Equals(rows[0].result(), expected.result));
  EXPECT_EQ(rows[0].host(), expected.host);
  EXPECT_EQ(rows[0].finished_unix_s(), 200);
  EXPECT_EQ(rows[0].artifact_bytes(), expected.artifact_bytes);
}

TEST_F(StoreQuery, UnknownFieldOrEmptyRangeNamesTheFieldAndListsTheFields) {
  v1::QueryResultsRequest request;
  *request.add_ranges() = range("wire.sped_m_per_s", 1, 2);
  std::string message = message_of<QueryError>([&] { store_.query(request, "m1"); });
  EXPECT_TRUE(contains(message, "wire.sped_m_per_s")) << message;
  EXPECT_TRUE(contains(message, "wire.speed_m_per_s")) << message;  // the list of fields
  EXPECT_TRUE(contains(message, "removal_rate_m_per_s")) << message;

  // Text columns are not ranges (grits have their own filter), and columns are not fields.
  for (const char* field : {"grains.grit", "numerics.integrator", "wire_speed_m_per_s", "hash", ""}) {
    request.mutable_ranges(0)->set_field(field);
    EXPECT_NE(message_of<QueryError>([&] { store_.query(request, "m1"); }), "") << field;
  }

  request.clear_ranges();
  *request.add_ranges() = range("wire.pressure_pa", 2e5, 1e5);
  message = message_of<QueryError>([&] { store_.query(request, "m1"); });
  EXPECT_TRUE(contains(message, "wire.pressure_pa")) << message;
  EXPECT_TRUE(contains(message, "2e+05")) << message;  // format_number's shortest spelling
  EXPECT_TRUE(contains(message, "1e+05")) << message;
}

TEST(StoreFields, QueryableFieldsAreTheSceneNumbersAndEveryMetric) {
  EXPECT_EQ(Store::queryable_fields(),
            (std::vector<std::string>{"seed", "window.length_um", "grains.count", "wire.speed_m_per_s",
                                      "wire.pressure_pa", "slurry.enabled", "slurry.viscosity_pa_s",
                                      "fracture.enabled", "fracture.critical_force_n", "run.sim_time_s",
                                      "removal_rate_m_per_s", "removal_rate_stderr_m_per_s", "rz_m",
                                      "preston_m2_per_n", "sim_time_s", "steps", "wall_s", "removal_events",
                                      "energy_relative_residual", "median_crack_depth_mean_m",
                                      "median_crack_depth_max_m"}));
}

TEST(StoreFields, EveryQueryableFieldFiltersItsOwnColumn) {
  // One row; a range that excludes its value must exclude it, field by field.
  TempDb db;
  Store store(db.path());
  store.put_result(make_result("h"));
  for (const std::string& field : Store::queryable_fields()) {
    v1::QueryResultsRequest wide;
    *wide.add_ranges() = range(field, -1e300, 1e300);
    EXPECT_EQ(store.query(wide, "m1").rows_size(), 1) << field;
    v1::QueryResultsRequest above;
    *above.add_ranges() = range(field, 1e300, std::nullopt);
    EXPECT_TRUE(store.query(above, "m1").rows().empty()) << field;
  }
}

// --- Concurrency ---

TEST(StoreConcurrency, FourThreadsOfWritersAllLand) {
  TempDb db;
  Store store(db.path());
  constexpr int kThreads = 4;
  constexpr int kJobsEach = 200;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&store, t] {
      for (int k = 0; k < kJobsEach; ++k) {
        const std::string id = numbered("t", t, k);
        store.insert_job(make_job(id, 0, v1::JobState::QUEUED, {{"thread", std::to_string(t)}}));
        if (k % 20 == 0) store.put_result(make_result("r-" + id));
        if (k % 50 == 0) store.jobs_in_states({v1::JobState::QUEUED});
      }
    });
  }
  for (std::thread& t : threads) t.join();

  const std::vector<v1::Job> queued = store.jobs_in_states({v1::JobState::QUEUED});
  ASSERT_EQ(queued.size(), static_cast<std::size_t>(kThreads * kJobsEach));
  const std::vector<std::string> queued_ids = ids(queued);
  EXPECT_EQ(std::set<std::string>(queued_ids.begin(), queued_ids.end()).size(), queued.size());
  // Each thread's jobs keep the order it submitted them in.
  std::map<std::string, int> next;
  for (const v1::Job& job : queued) {
    const std::string thread = job.labels().at("thread");
    EXPECT_EQ(job.job_id(), numbered("t", std::stoi(thread), next[thread]++));
  }
  v1::QueryResultsRequest every;
  every.set_model_version("*");
  EXPECT_EQ(store.query(every, "m1").rows_size(), kThreads * kJobsEach / 20);
}

TEST(StoreConcurrency, TwoConnectionsOnOneFileWaitForEachOther) {
  // As two server processes would: separate connections, so SQLite's locks and the busy
  // timeout, not the store's mutex, keep them apart.
  TempDb db;
  Store first(db.path());
  Store second(db.path());
  constexpr int kJobsEach = 200;
  auto writer = [](Store& store, const std::string& prefix) {
    for (int k = 0; k < kJobsEach; ++k) store.insert_job(make_job(numbered(prefix, k)));
  };
  std::thread a(writer, std::ref(first), "a");
  std::thread b(writer, std::ref(second), "b");
  a.join();
  b.join();
  EXPECT_EQ(first.jobs_in_states({v1::JobState::QUEUED}).size(), 2u * kJobsEach);
  EXPECT_EQ(second.jobs_in_states({v1::JobState::QUEUED}).size(), 2u * kJobsEach);
}

// --- Finished jobs past an age (kerf-server --keep-jobs) ---

TEST(StoreJobs, FinishedJobsPastAnAgeLeaveTheTableAndTheirResultsStay) {
  TempDb db;
  Store store(db.path());
  const auto job_at = [](const std::string& id, v1::JobState::Value state, double finished) {
    v1::Job job = make_job(id, 0, state, {{"who", "ana"}});
    job.set_finished_unix_s(finished);
    return job;
  };
  store.insert_job(job_at("old-done", v1::JobState::SUCCEEDED, 100.0));
  store.insert_job(job_at("old-failed", v1::JobState::FAILED, 150.0));
  store.insert_job(job_at("new-done", v1::JobState::CANCELLED, 300.0));
  store.insert_job(job_at("queued", v1::JobState::QUEUED, 0.0));
  v1::Job running = job_at("running", v1::JobState::RUNNING, 0.0);
  store.insert_job(running);
  running.set_finished_unix_s(50.0);  // a stale end time of an earlier attempt: still running
  store.update_job(running);
  store.put_result(make_result("h1"));
  EXPECT_EQ(store.forget_finished_jobs(200.0), 2);
  EXPECT_FALSE(store.job("old-done").has_value());
  EXPECT_FALSE(store.job("old-failed").has_value());
  EXPECT_TRUE(store.job("new-done").has_value());
  EXPECT_TRUE(store.job("queued").has_value());
  EXPECT_TRUE(store.job("running").has_value());
  EXPECT_TRUE(store.cached_result("h1").has_value());
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("SELECT count(*) FROM job_labels WHERE job_id LIKE 'old-%'"), "0");  // with their labels
  EXPECT_EQ(store.forget_finished_jobs(200.0), 0);
}

TEST(StoreFile, SchemaTwoGainsTheJobsEndTimeFromTheirMessages) {
  TempDb db;
  {
    Store store(db.path());
    v1::Job done = make_job("done", 0, v1::JobState::SUCCEEDED);
    done.set_finished_unix_s(1234.5);
    store.insert_job(done);
    store.insert_job(make_job("waiting"));
  }
  {
    RawDb raw(db.path());
    raw.exec("DROP INDEX jobs_by_end; ALTER TABLE jobs DROP COLUMN finished_unix_s; PRAGMA user_version = 2");
  }
  Store store(db.path());
  EXPECT_EQ(store.schema_version(), 3);
  RawDb raw(db.path());
  EXPECT_EQ(raw.text("SELECT finished_unix_s FROM jobs WHERE job_id = 'done'"), "1234.5");
  EXPECT_EQ(raw.text("SELECT finished_unix_s FROM jobs WHERE job_id = 'waiting'"), "0.0");
  EXPECT_EQ(store.forget_finished_jobs(2000.0), 1);
}

}  // namespace
}  // namespace kerf::store
