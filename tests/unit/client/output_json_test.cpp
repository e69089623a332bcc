// The --json objects: the contract's job object (submit, submit --watch, watch, result), the
// list array and the query array.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "output_json.h"
#include "output_text.h"

namespace kerf::client {
namespace {

kerf::v1::Job job(kerf::v1::JobState::Value state) {
  kerf::v1::Job j;
  j.set_job_id("j-7");
  j.set_hash("abc123");
  j.set_state(state);
  return j;
}

TEST(SubmittedJson, IdHashCached) {
  kerf::v1::Job j = job(kerf::v1::JobState::QUEUED);
  EXPECT_EQ(submitted_json(j), R"({"job_id":"j-7","hash":"abc123","cached":false,"attached":false})");
  j.set_cached(true);
  EXPECT_EQ(submitted_json(j), R"({"job_id":"j-7","hash":"abc123","cached":true,"attached":false})");
  j.set_cached(false);
  j.set_attached(true);
  EXPECT_EQ(submitted_json(j), R"({"job_id":"j-7","hash":"abc123","cached":false,"attached":true})");
}

// The result is the RunResult message as kerf-sim run --json prints it: every field in the
// .proto's order, an unset error null, the scene an object.
TEST(OutcomeJson, SucceededHoldsTheResultAsKerfSimPrintsIt) {
  JobOutcome outcome;
  outcome.job = job(kerf::v1::JobState::SUCCEEDED);
  outcome.job.set_cached(true);
  kerf::v1::RunResult result;
  result.set_removal_rate_m_per_s(9.2e-5);
  result.mutable_scene()->set_seed(1);
  outcome.result = result;
  const std::string json = outcome_json(outcome);
  EXPECT_EQ(json.rfind(R"({"job_id":"j-7","hash":"abc123","cached":true,"state":"SUCCEEDED","error":null,)"
                       R"("result":{"removal_rate_m_per_s":9.2e-05,"removal_rate_stderr_m_per_s":0.0,)",
                       0),
            0u)
      << json;
  EXPECT_NE(json.find(R"("stop_reason":"","error":null,"warnings":[],)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("scene":{"seed":1,"window":null,)"), std::string::npos) << json;
}

TEST(OutcomeJson, StringsAreEscapedAndNonUtf8BytesReplaced) {
  JobOutcome outcome;
  outcome.job = job(kerf::v1::JobState::FAILED);
  outcome.job.set_error(std::string("q\"b\\ \b\f\r\t \x01\x1f\0 \xc2\xb1 \xff", 18));
  // UTF-8 passes through; the byte 0xff, which is not UTF-8, becomes U+FFFD.
  EXPECT_NE(outcome_json(outcome).find("\"error\":\"q\\\"b\\\\ \\b\\f\\r\\t \\u0001\\u001f\\u0000 \xc2\xb1 \xef\xbf\xbd\""),
            std::string::npos)
      << outcome_json(outcome);
}

TEST(OutcomeJson, FailedHasItsErrorAndNoResult) {
  JobOutcome outcome;
  outcome.job = job(kerf::v1::JobState::FAILED);
  outcome.job.set_error("unstable: grain 3 \"wedged\"\nat t = 4.4e-05 s");
  EXPECT_EQ(outcome_json(outcome),
            R"({"job_id":"j-7","hash":"abc123","cached":false,"state":"FAILED",)"
            R"("error":"unstable: grain 3 \"wedged\"\nat t = 4.4e-05 s","result":null})");
  outcome.job.set_state(kerf::v1::JobState::CANCELLED);
  outcome.job.clear_error();
  EXPECT_NE(outcome_json(outcome).find(R"("state":"CANCELLED","error":null,"result":null)"),
            std::string::npos);
}

TEST(OutcomeJson, NumbersExactNonFiniteNullCountsAsNumbers) {
  JobOutcome outcome;
  outcome.job = job(kerf::v1::JobState::SUCCEEDED);
  kerf::v1::RunResult result;
  result.set_removal_rate_m_per_s(0.1 + 0.2);
  result.set_steps(15600000);
  result.set_state_digest("d1");
  result.set_rz_m(std::numeric_limits<double>::quiet_NaN());
  result.set_preston_m2_per_n(std::numeric_limits<double>::infinity());
  result.set_wall_s(std::numeric_limits<double>::denorm_min());
  outcome.result = result;
  const std::string json = outcome_json(outcome);
  EXPECT_NE(json.find(R"("rz_m":null,"preston_m2_per_n":null,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("wall_s":5e-324,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("result":{"removal_rate_m_per_s":0.30000000000000004,)"),
            std::string::npos)
      << json;
  EXPECT_NE(json.find(R"("steps":15600000,)"), std::string::npos);
  EXPECT_NE(json.find(R"("state_digest":"d1")"), std::string::npos);
}

TEST(JobsJson, ArrayOfJobsWithSortedLabels) {
  kerf::v1::ListResponse response;
  EXPECT_EQ(jobs_json(response), "[]");
  kerf::v1::Job* j = response.add_jobs();
  *j = job(kerf::v1::JobState::RUNNING);
  j->mutable_labels()->insert({"z", "1"});
  j->mutable_labels()->insert({"a", "2"});
  j->mutable_progress()->set_sim_time_s(2.5e-5);
  response.add_jobs()->set_job_id("j-8");
  const std::string json = jobs_json(response);
  EXPECT_EQ(json.front(), '[');
  EXPECT_EQ(json.back(), ']');
  EXPECT_NE(json.find(R"("labels":{"a":"2","z":"1"})"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("progress":{"sim_time_s":2.5e-05,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"(},{"job_id":"j-8")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("state":"UNKNOWN")"), std::string::npos) << json;
}

TEST(QueryJson, ColumnsSceneWithProtoNamesAndResult) {
  kerf::v1::QueryResultsResponse response;
  kerf::v1::ResultRow* row = response.add_rows();
  row->set_hash("h1");
  row->mutable_scene()->mutable_wire()->set_speed_m_per_s(10);
  row->mutable_scene()->mutable_run()->set_sim_time_s(1e-4);
  row->mutable_result()->set_removal_rate_m_per_s(9.2e-5);
  const std::string json = query_json(response);
  EXPECT_EQ(json.rfind(R"([{"hash":"h1","model_version":"","job_id":"","grains.grit":null,)", 0),
            0u)
      << json;
  EXPECT_NE(json.find(R"("wire.speed_m_per_s":10.0,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("removal_rate_m_per_s":9.2e-05,)"), std::string::npos) << json;
  // The proto's field names: speed_m_per_s, not speedMPerS; unset keys null.
  EXPECT_NE(json.find(R"("wire":{"speed_m_per_s":10.0,"pressure_pa":null,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("run":{"sim_time_s":0.0001,)"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("result":{"removal_rate_m_per_s":9.2e-05,)"), std::string::npos) << json;
}

TEST(OutcomeText, StateLineAndMainResults) {
  JobOutcome outcome;
  outcome.job = job(kerf::v1::JobState::SUCCEEDED);
  outcome.job.set_cached(true);
  kerf::v1::RunResult result;
  result.set_removal_rate_m_per_s(9.2e-5);
  result.set_removal_rate_stderr_m_per_s(4.8e-5);
  result.set_rz_m(1.9e-6);
  result.set_steps(100);
  result.set_removal_events(7);
  outcome.result = result;
  const std::string text = outcome_text(outcome);
  EXPECT_EQ(text.substr(0, text.find('\n')), "job j-7: SUCCEEDED (cached)");
  EXPECT_NE(text.find("removal rate      9.2e-05 +- 4.8e-05 m/s\n"), std::string::npos) << text;
  EXPECT_NE(text.find("Rz                1.9e-06 m\n"), std::string::npos) << text;
  EXPECT_NE(text.find("removal events    7\n"), std::string::npos) << text;

  outcome.job.set_state(kerf::v1::JobState::FAILED);
  outcome.job.set_error("unstable\nat t = 0");
  EXPECT_EQ(outcome_text(outcome),
            "job j-7: FAILED (cached): unstable at t = 0\nhash              abc123\n");
}

TEST(SubmittedText, IdFirstThenCached) {
  kerf::v1::Job j = job(kerf::v1::JobState::QUEUED);
  EXPECT_EQ(submitted_text(j), "j-7\n");
  j.set_cached(true);
  EXPECT_EQ(submitted_text(j), "j-7\ncached\n");
  j.set_cached(false);
  j.set_attached(true);
  EXPECT_EQ(submitted_text(j), "j-7\nattached\n");
}

}  // namespace
}  // namespace kerf::client
