// kerf's one JSON spelling of a message: what differs from protobuf's mapping (counts as
// numbers, every field, null for unset presence and for non-finite doubles), and that
// protobuf's parser reads it back to the same message.
#include <gtest/gtest.h>
#include <google/protobuf/util/json_util.h>
#include <google/protobuf/util/message_differencer.h>

#include <cstdint>
#include <limits>

#include "kerf/json/message_json.h"
#include "kerf/v1/service.pb.h"

namespace kerf {
namespace {

TEST(MessageJson, CountsAreNumbersUnsetPresenceAndNonFiniteAreNull) {
  kerf::v1::RunResult r;
  r.set_steps(std::int64_t{1} << 53);
  r.set_rz_m(std::numeric_limits<double>::quiet_NaN());
  r.set_preston_m2_per_n(-std::numeric_limits<double>::infinity());
  r.set_removal_rate_m_per_s(0.1 + 0.2);
  const nlohmann::ordered_json j = message_json(r);
  EXPECT_TRUE(j["steps"].is_number_integer());
  EXPECT_EQ(j["steps"].get<std::int64_t>(), std::int64_t{1} << 53);
  EXPECT_TRUE(j["rz_m"].is_null());
  EXPECT_TRUE(j["preston_m2_per_n"].is_null());
  EXPECT_EQ(j["removal_rate_m_per_s"].get<double>(), 0.1 + 0.2);  // shortest round trip, exact
  EXPECT_TRUE(j["error"].is_null());                              // optional, unset
  EXPECT_TRUE(j["removal_rate_relative_error"].is_null());
  EXPECT_TRUE(j["scene"].is_null());                              // a message, unset
  EXPECT_EQ(j["removal_events"], 0);                              // plain proto3: there, zero
  EXPECT_EQ(j["warnings"], nlohmann::ordered_json::array());
  // Every field, in the .proto's order.
  const auto* d = kerf::v1::RunResult::descriptor();
  ASSERT_EQ(static_cast<int>(j.size()), d->field_count());
  int k = 0;
  for (const auto& [key, value] : j.items()) EXPECT_EQ(key, d->field(k++)->name());
  r.set_error("");  // set, though empty: presence, not value, decides
  EXPECT_EQ(message_json(r)["error"], "");
}

TEST(MessageJson, EnumsByNameMapsAsObjectsNestedMessages) {
  kerf::v1::Job job;
  job.set_state(kerf::v1::JobState::RUNNING);
  (*job.mutable_labels())["study"] = "speed";
  job.mutable_progress()->set_steps(7);
  job.mutable_scene()->mutable_wire()->set_speed_m_per_s(20.0);
  const nlohmann::ordered_json j = message_json(job);
  EXPECT_EQ(j["state"], "RUNNING");
  EXPECT_EQ(j["labels"], nlohmann::ordered_json({{"study", "speed"}}));
  EXPECT_EQ(j["progress"]["steps"], 7);
  EXPECT_EQ(j["scene"]["wire"]["speed_m_per_s"], 20.0);
  EXPECT_TRUE(j["scene"]["wire"]["pressure_pa"].is_null());
  EXPECT_TRUE(j["scene"]["grains"].is_null());
}

TEST(MessageJson, ProtobufsParserReadsItBackToTheSameMessage) {
  kerf::v1::Job job;
  job.set_job_id("job-1");
  job.set_state(kerf::v1::JobState::SUCCEEDED);
  (*job.mutable_labels())["a"] = "1";
  (*job.mutable_labels())["b"] = "2";
  job.mutable_progress()->set_steps(123456789012LL);
  job.mutable_scene()->set_seed(18446744073709551615ULL);  // beyond 2^53: see the header
  job.mutable_scene()->mutable_wire()->set_pressure_pa(1e5);
  kerf::v1::Job back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(message_json_text(job), &back).ok());
  EXPECT_EQ(back.scene().wire().pressure_pa(), 1e5);
  EXPECT_FALSE(back.scene().wire().has_speed_m_per_s());  // null reads as unset
  job.mutable_scene()->set_seed(42);                       // within 2^53 the whole message is exact
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(message_json_text(job), &back).ok());
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(back, job));
}

}  // namespace
}  // namespace kerf
