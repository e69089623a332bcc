// CSV of query results: quoting, exact numbers, the header of field names; and the table.
#include <gtest/gtest.h>

#include <cstdlib>

#include "output_csv.h"
#include "output_text.h"
#include "text_table.h"

namespace kerf::client {
namespace {

kerf::v1::ResultRow sample_row() {
  kerf::v1::ResultRow row;
  row.set_hash("0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef");
  row.set_model_version("kerf-2024.1");
  row.set_job_id("j-1");
  row.mutable_scene()->mutable_grains()->set_grit("F500");
  row.mutable_scene()->mutable_grains()->set_count(40);
  row.mutable_scene()->mutable_wire()->set_speed_m_per_s(10);
  row.mutable_scene()->mutable_wire()->set_pressure_pa(1.0e5);
  auto* r = row.mutable_result();
  r->set_sim_time_s(1e-3);
  r->set_removal_rate_m_per_s(9.2e-5);
  r->set_removal_rate_stderr_m_per_s(0.1 + 0.2);
  r->set_rz_m(1.9e-6);
  r->set_preston_m2_per_n(9.2e-11);
  r->set_removal_events(7);
  r->set_wall_s(142.25);
  row.set_finished_unix_s(1714564800.5);
  row.set_host("lab,one");
  row.set_artifact_bytes(123456);
  return row;
}

TEST(CsvField, QuotesOnlyWhenNeeded) {
  EXPECT_EQ(csv_field("F500"), "F500");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(CsvRow, JoinsWithCommasAndEndsTheLine) {
  EXPECT_EQ(csv_row({"a", "b,c", ""}), "a,\"b,c\",\n");
  EXPECT_EQ(csv_row({}), "\n");
}

TEST(CsvCell, NumbersAreExact) {
  Cell real;
  real.kind = Cell::kReal;
  real.real = 0.1 + 0.2;
  EXPECT_EQ(csv_cell(real), "0.30000000000000004");
  EXPECT_EQ(std::strtod(csv_cell(real).c_str(), nullptr), real.real);
  Cell integer;
  integer.kind = Cell::kInteger;
  integer.integer = 15600000;
  EXPECT_EQ(csv_cell(integer), "15600000");
  EXPECT_EQ(csv_cell(Cell{}), "");
}

TEST(QueryCsv, HeaderOfFieldNamesThenOneRowPerResult) {
  kerf::v1::QueryResultsResponse response;
  *response.add_rows() = sample_row();
  const std::string csv = query_csv(response);
  const std::string header =
      "hash,model_version,job_id,grains.grit,grains.count,wire.speed_m_per_s,wire.pressure_pa,"
      "sim_time_s,removal_rate_m_per_s,removal_rate_stderr_m_per_s,rz_m,preston_m2_per_n,"
      "removal_events,wall_s,finished_unix_s,host,artifact_bytes\n";
  const std::string row =
      "0123456789abcdef0123456789abcdef0123456789abcdef0123456789abcdef,kerf-2024.1,j-1,F500,40,"
      "10,1e+05,0.001,9.2e-05,0.30000000000000004,1.9e-06,9.2e-11,7,142.25,1714564800.5,"
      "\"lab,one\",123456\n";
  EXPECT_EQ(csv, header + row);
}

TEST(QueryCsv, MissingSceneFieldsAreEmpty) {
  kerf::v1::QueryResultsResponse response;
  response.add_rows()->set_hash("h");
  const std::string csv = query_csv(response);
  const std::string second_line = csv.substr(csv.find('\n') + 1);
  EXPECT_EQ(second_line, "h,,,,,,,0,0,0,0,0,0,0,0,,0\n");
}

TEST(QueryTable, ShortHashAndShortNumbers) {
  kerf::v1::QueryResultsResponse response;
  *response.add_rows() = sample_row();
  const std::string table = query_table(response);
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "hash          grit  grains  speed m/s  pressure Pa  sim time s  rate m/s  +- m/s     "
            "Rz m  Preston m2/N  events  wall s");
  EXPECT_NE(table.find("0123456789ab  F500      40         10        1e+05       0.001   9.2e-05"),
            std::string::npos)
      << table;
  EXPECT_EQ(table.find("0123456789abc"), std::string::npos);
}

TEST(TextTable, PadsAndAligns) {
  const std::string table =
      format_table({{"name"}, {"n", true}}, {{"a", "1"}, {"long name", "100"}, {"short"}});
  EXPECT_EQ(table,
            "name         n\n"
            "a            1\n"
            "long name  100\n"
            "short\n");
}

TEST(JobsTable, OneLinePerJob) {
  kerf::v1::ListResponse response;
  kerf::v1::Job* job = response.add_jobs();
  job->set_job_id("j-1");
  job->set_state(kerf::v1::JobState::RUNNING);
  job->set_hash("fedcba9876543210fedcba");
  job->set_priority(2);
  job->mutable_labels()->insert({"study", "speed"});
  job->mutable_labels()->insert({"rep", "1"});
  job->set_submitted_unix_s(1714564800.9);
  job->mutable_progress()->set_sim_time_s(2.5e-5);
  job->mutable_progress()->set_target_sim_time_s(1e-4);
  EXPECT_EQ(jobs_table(response),
            "id   state    hash          priority  labels             submitted             progress\n"
            "j-1  RUNNING  fedcba987654         2  rep=1,study=speed  2024-05-01T12:00:00Z     25.0%\n");
}

}  // namespace
}  // namespace kerf::client
