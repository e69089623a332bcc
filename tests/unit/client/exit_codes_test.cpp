// Exit codes from gRPC status codes, and the one-line error report.
#include <gtest/gtest.h>

#include "error_report.h"
#include "exit_codes.h"
#include "job_outcome.h"

namespace kerf::client {
namespace {

using grpc::StatusCode;

TEST(ExitCodes, FromStatusCodes) {
  EXPECT_EQ(exit_code_for(StatusCode::OK), 0);
  EXPECT_EQ(exit_code_for(StatusCode::INVALID_ARGUMENT), 2);
  EXPECT_EQ(exit_code_for(StatusCode::NOT_FOUND), 3);
  EXPECT_EQ(exit_code_for(StatusCode::UNAVAILABLE), 4);
  EXPECT_EQ(exit_code_for(StatusCode::DEADLINE_EXCEEDED), 4);
  EXPECT_EQ(exit_code_for(StatusCode::RESOURCE_EXHAUSTED), 5);
  EXPECT_EQ(exit_code_for(StatusCode::UNAUTHENTICATED), 9);
  EXPECT_EQ(exit_code_for(StatusCode::PERMISSION_DENIED), 9);
  for (const StatusCode code :
       {StatusCode::CANCELLED, StatusCode::UNKNOWN, StatusCode::ALREADY_EXISTS,
        StatusCode::FAILED_PRECONDITION, StatusCode::ABORTED,
        StatusCode::OUT_OF_RANGE, StatusCode::UNIMPLEMENTED, StatusCode::INTERNAL,
        StatusCode::DATA_LOSS}) {
    EXPECT_EQ(exit_code_for(code), 7) << status_code_name(code);
  }
}

// A full queue passes later (5); a request over a limit never does (8): the trailer says which,
// and without one (gRPC's own message size limit) it is a limit.
TEST(ExitCodes, ARefusalTellsAFullQueueFromALimit) {
  EXPECT_EQ(exit_code_for_refusal(StatusCode::RESOURCE_EXHAUSTED, "queue-full"), 5);
  EXPECT_EQ(exit_code_for_refusal(StatusCode::RESOURCE_EXHAUSTED, "over-limit"), 8);
  EXPECT_EQ(exit_code_for_refusal(StatusCode::RESOURCE_EXHAUSTED, ""), 8);
  EXPECT_EQ(exit_code_for_refusal(StatusCode::INVALID_ARGUMENT, "queue-full"), 2);
  EXPECT_EQ(exit_code_for_refusal(StatusCode::UNAVAILABLE, ""), 4);
}

TEST(ExitCodes, CallsNeedingAFinishedJobReadFailedPreconditionAsNotFinished) {
  EXPECT_EQ(exit_code_for_finished_job_call(StatusCode::FAILED_PRECONDITION), 6);
  EXPECT_EQ(exit_code_for_finished_job_call(StatusCode::NOT_FOUND), 3);
  EXPECT_EQ(exit_code_for_finished_job_call(StatusCode::UNAVAILABLE), 4);
  EXPECT_EQ(exit_code_for_finished_job_call(StatusCode::INTERNAL), 7);
}

TEST(ExitCodes, FromTheJobsEnd) {
  JobOutcome outcome;
  outcome.job.set_state(kerf::v1::JobState::SUCCEEDED);
  EXPECT_EQ(exit_code_for(outcome), 0);
  outcome.job.set_state(kerf::v1::JobState::FAILED);
  EXPECT_EQ(exit_code_for(outcome), 1);
  outcome.job.set_state(kerf::v1::JobState::CANCELLED);
  EXPECT_EQ(exit_code_for(outcome), 1);
  for (const auto state : {kerf::v1::JobState::UNKNOWN, kerf::v1::JobState::CACHE_CHECK,
                           kerf::v1::JobState::QUEUED, kerf::v1::JobState::RUNNING}) {
    outcome.job.set_state(state);
    EXPECT_EQ(exit_code_for(outcome), 6);
    EXPECT_FALSE(is_finished(state));
  }
}

TEST(StatusCodeName, CanonicalNames) {
  EXPECT_EQ(status_code_name(StatusCode::INVALID_ARGUMENT), "INVALID_ARGUMENT");
  EXPECT_EQ(status_code_name(StatusCode::RESOURCE_EXHAUSTED), "RESOURCE_EXHAUSTED");
  EXPECT_EQ(status_code_name(StatusCode::UNAVAILABLE), "UNAVAILABLE");
  EXPECT_EQ(status_code_name(StatusCode::OK), "OK");
}

TEST(ErrorLine, VerbCodeAndMessageOnOneLine) {
  EXPECT_EQ(error_line("submit", grpc::Status(StatusCode::INVALID_ARGUMENT,
                                              "wire.speed_m_per_s = -1: must be > 0")),
            "kerf: submit: INVALID_ARGUMENT: wire.speed_m_per_s = -1: must be > 0");
  EXPECT_EQ(error_line("result", grpc::Status(StatusCode::NOT_FOUND, "no job 'x'\nat all\n")),
            "kerf: result: NOT_FOUND: no job 'x' at all");
  EXPECT_EQ(error_line("submit", "a.json: not a valid scene"), "kerf: submit: a.json: not a valid scene");
}

}  // namespace
}  // namespace kerf::client
