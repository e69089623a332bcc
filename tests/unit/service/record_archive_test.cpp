// The record archive's uploads: a record arrives in pieces in order, is kept only whole, and a
// piece of an upload that has ended is refused, never written.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "service/record_archive.h"
#include "service/record_bound.h"
#include "service/service_error.h"

namespace kerf::server {
namespace {

struct Fixture {
  explicit Fixture(const std::string& name)
      : dir(std::filesystem::path(testing::TempDir()) / ("kerf-archive-" + name)),
        store((prepare(dir) / "kerf.db").string()),
        archive(store, dir / "runs", 0) {}
  static const std::filesystem::path& prepare(const std::filesystem::path& dir) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
  }
  std::filesystem::path dir;
  store::Store store;
  RecordArchive archive;
};

std::string contents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

ErrorKind refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const ServiceError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "not refused";
  return ErrorKind::kInternal;
}

TEST(RecordArchive, AWholeUploadBecomesTheRecordAndNothingElseStays) {
  Fixture f("whole");
  const std::string record = (f.dir / "runs" / "job-a-1.h5").string();
  // What an earlier upload of this attempt left: the first piece starts the file afresh.
  std::ofstream(record + ".part") << "stale bytes of an earlier upload";
  f.archive.begin_upload("lease-1", record, 1 << 20);
  EXPECT_EQ(f.archive.append("lease-1", 0, "abc"), 3);
  EXPECT_EQ(refusal([&] { f.archive.append("lease-1", 4, "x"); }), ErrorKind::kInvalidArgument);  // a gap
  EXPECT_EQ(f.archive.append("lease-1", 3, "defg"), 7);
  // Its answer lost, the same piece comes again: answered with the count, not written twice.
  EXPECT_EQ(f.archive.append("lease-1", 3, "defg"), 7);
  EXPECT_EQ(refusal([&] { f.archive.append("lease-1", 5, "xyz"); }), ErrorKind::kInvalidArgument);  // past the end
  EXPECT_EQ(refusal([&] { f.archive.append("lease-1", 9, "x"); }), ErrorKind::kInvalidArgument);    // a gap
  EXPECT_EQ(f.archive.keep_upload("lease-1", 7), "");
  EXPECT_EQ(contents(record), "abcdefg");
  EXPECT_FALSE(std::filesystem::exists(record + ".part"));
  // Ended: a late piece is refused and writes nothing.
  EXPECT_EQ(refusal([&] { f.archive.append("lease-1", 7, "h"); }), ErrorKind::kFailedPrecondition);
  EXPECT_EQ(contents(record), "abcdefg");
}

TEST(RecordArchive, AnIncompleteOrDiscardedUploadLeavesNoRecord) {
  Fixture f("incomplete");
  const std::string record = (f.dir / "runs" / "job-b-1.h5").string();
  f.archive.begin_upload("lease-2", record, 1 << 20);
  f.archive.append("lease-2", 0, "abc");
  EXPECT_EQ(f.archive.keep_upload("lease-2", 10), "the run record arrived incomplete: 3 of 10 bytes");
  EXPECT_FALSE(std::filesystem::exists(record));
  EXPECT_FALSE(std::filesystem::exists(record + ".part"));

  f.archive.begin_upload("lease-3", record, 1 << 20);
  f.archive.append("lease-3", 0, "abc");
  f.archive.discard_upload("lease-3");
  EXPECT_FALSE(std::filesystem::exists(record + ".part"));
  EXPECT_EQ(refusal([&] { f.archive.append("lease-3", 3, "d"); }), ErrorKind::kFailedPrecondition);
  EXPECT_EQ(refusal([&] { f.archive.append("lease-never", 0, "d"); }), ErrorKind::kFailedPrecondition);
}

TEST(RecordArchive, AnUploadPastWhatItsSceneCanProduceIsRefusedAndWritesNothingMore) {
  Fixture f("bounded");
  const std::string record = (f.dir / "runs" / "job-e-1.h5").string();
  f.archive.begin_upload("lease-4", record, 8);
  EXPECT_EQ(f.archive.append("lease-4", 0, "abcde"), 5);
  EXPECT_EQ(refusal([&] { f.archive.append("lease-4", 5, "fghi"); }), ErrorKind::kOverLimit);
  EXPECT_EQ(contents(record + ".part"), "abcde");
  EXPECT_EQ(f.archive.append("lease-4", 5, "fgh"), 8);  // up to the bound, exactly
  EXPECT_EQ(f.archive.keep_upload("lease-4", 8), "");
  EXPECT_EQ(contents(record), "abcdefgh");
}

TEST(RecordBound, AnHonestRecordIsFarInsideItAndItGrowsWithTheSceneOnly) {
  kerf::v1::Scene scene;
  scene.mutable_grains()->set_count(40);
  scene.mutable_run()->set_sim_time_s(2e-4);
  scene.mutable_output()->set_snapshot_interval_s(1e-7);
  // The reference scene at 20 m/s over these 2e-4 s writes a 30 MB record (2001 snapshots).
  const std::int64_t reference = most_record_bytes(scene);
  EXPECT_GT(reference, 4 * 30'000'000LL);
  EXPECT_LT(reference, 2'000'000'000LL);
  scene.mutable_output()->set_snapshot_interval_s(0.0);  // no snapshots: only the fixed part
  EXPECT_LT(most_record_bytes(scene), reference / 2);
  scene.mutable_output()->set_snapshot_interval_s(1e-7);
  scene.mutable_grains()->set_count(4000);
  EXPECT_GT(most_record_bytes(scene), reference);
}

TEST(RecordArchive, StartUpRemovesUnfinishedUploadsOnly) {
  Fixture f("start-up");
  std::ofstream(f.dir / "runs" / "job-c-1.h5.part") << "half";
  std::ofstream(f.dir / "runs" / "job-d-1.h5") << "whole";
  f.archive.remove_partial_uploads();
  EXPECT_FALSE(std::filesystem::exists(f.dir / "runs" / "job-c-1.h5.part"));
  EXPECT_TRUE(std::filesystem::exists(f.dir / "runs" / "job-d-1.h5"));
}

}  // namespace
}  // namespace kerf::server

namespace kerf::server {
namespace {

TEST(RecordArchive, AFinishedJobsEarlierAttemptsGoWithTheirCheckpointSideFiles) {
  Fixture f("earlier-attempts");
  kerf::v1::Job job;
  job.set_job_id("job-e");
  job.set_attempts(3);
  const auto runs = f.dir / "runs";
  for (const char* name : {"job-e-1.h5", "job-e-1.h5.checkpoint", "job-e-2.h5.checkpoint", "job-e-3.h5"}) {
    std::ofstream(runs / name) << "x";
  }
  f.archive.remove_earlier_attempts(job);
  EXPECT_FALSE(std::filesystem::exists(runs / "job-e-1.h5"));
  EXPECT_FALSE(std::filesystem::exists(runs / "job-e-1.h5.checkpoint"));
  EXPECT_FALSE(std::filesystem::exists(runs / "job-e-2.h5.checkpoint"));  // a killed run's, without its record
  EXPECT_TRUE(std::filesystem::exists(runs / "job-e-3.h5"));              // the last attempt's is the record
}

TEST(RecordArchive, MakingARecordDurableSaysWhyWhenItCannot) {
  Fixture f("durable");
  const std::string record = (f.dir / "runs" / "job-f-1.h5").string();
  std::ofstream(record) << "x";
  EXPECT_EQ(f.archive.make_durable(record), "");
  const std::string missing = (f.dir / "runs" / "job-g-1.h5").string();
  const std::string why = f.archive.make_durable(missing);
  EXPECT_NE(why.find(missing), std::string::npos) << why;
  EXPECT_NE(why.find("No such file"), std::string::npos) << why;
}

}  // namespace
}  // namespace kerf::server
