// The progress line and when it is written: redrawn in place on a terminal, throttled plain
// lines in a log.
#include <gtest/gtest.h>

#include "progress_bar.h"

namespace kerf::client {
namespace {

kerf::v1::Progress progress(double t, double target) {
  kerf::v1::Progress p;
  p.set_sim_time_s(t);
  p.set_target_sim_time_s(target);
  p.set_steps(1234567);
  p.set_removal_events(7);
  p.set_removal_rate_m_per_s(9.2e-5);
  p.set_removal_rate_stderr_m_per_s(4.8e-5);
  return p;
}

kerf::v1::Job job_in(kerf::v1::JobState::Value state) {
  kerf::v1::Job job;
  job.set_state(state);
  return job;
}

TEST(ProgressLine, EveryQuantity) {
  EXPECT_EQ(format_progress_line(kerf::v1::JobState::RUNNING, progress(4.52e-5, 1e-4)),
            "RUNNING [#########-----------]  45.2%  t 4.52e-05/0.0001 s  rr 9.2e-05 +- 4.8e-05 m/s"
            "  events 7  steps 1234567");
}

TEST(ProgressLine, NoErrorEstimateYet) {
  kerf::v1::Progress p = progress(1e-5, 1e-4);
  p.set_removal_rate_stderr_m_per_s(0.0);
  p.set_removal_rate_m_per_s(0.0);
  EXPECT_EQ(format_progress_line(kerf::v1::JobState::RUNNING, p),
            "RUNNING [##------------------]  10.0%  t 1e-05/0.0001 s  rr 0 m/s  events 7"
            "  steps 1234567");
}

TEST(ProgressLine, NoTargetNoBar) {
  EXPECT_EQ(format_progress_line(kerf::v1::JobState::QUEUED, kerf::v1::Progress{}),
            "QUEUED  t 0 s  rr 0 m/s  events 0  steps 0");
}

TEST(ProgressLine, ClampedAtBothEnds) {
  const std::string full = format_progress_line(kerf::v1::JobState::SUCCEEDED, progress(2e-4, 1e-4));
  EXPECT_NE(full.find("[####################] 100.0%"), std::string::npos) << full;
  const std::string empty = format_progress_line(kerf::v1::JobState::RUNNING, progress(-1, 1e-4));
  EXPECT_NE(empty.find("[--------------------]   0.0%"), std::string::npos) << empty;
}

struct Recorder {
  std::vector<std::string> writes;
  ProgressBar::Sink sink() {
    return [this](std::string_view text) { writes.emplace_back(text); };
  }
};

TEST(ProgressBar, TerminalRedrawsOneLine) {
  Recorder r;
  ProgressBar bar(r.sink(), /*redraw=*/true);
  bar.job(job_in(kerf::v1::JobState::RUNNING), 0.0);
  bar.progress(progress(1e-5, 1e-4), 0.1);
  bar.progress(progress(2e-5, 1e-4), 0.2);
  bar.finish();
  ASSERT_EQ(r.writes.size(), 4u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(r.writes[k].front(), '\r');
    EXPECT_EQ(r.writes[k].substr(r.writes[k].size() - 3), "\x1b[K");
    EXPECT_EQ(r.writes[k].find('\n'), std::string::npos);
  }
  EXPECT_NE(r.writes[2].find("t 2e-05/0.0001 s"), std::string::npos);
  EXPECT_EQ(r.writes[3], "\n");
}

TEST(ProgressBar, RedrawnLineFitsTheTerminal) {
  Recorder r;
  ProgressBar bar(r.sink(), /*redraw=*/true, 2.0, /*width=*/40);
  bar.job(job_in(kerf::v1::JobState::RUNNING), 0.0);
  bar.progress(progress(1e-5, 1e-4), 0.0);
  ASSERT_EQ(r.writes.size(), 2u);
  EXPECT_EQ(r.writes[1], "\rRUNNING [##------------------]  10.0%  \x1b[K");
}

TEST(ProgressBar, ProgressBeforeTheFirstJobEventWaitsForIt) {
  Recorder r;
  ProgressBar running(r.sink(), false);
  running.progress(progress(1e-5, 1e-4), 0.0);
  EXPECT_TRUE(r.writes.empty());
  running.job(job_in(kerf::v1::JobState::RUNNING), 0.1);
  ASSERT_EQ(r.writes.size(), 1u);
  EXPECT_EQ(r.writes[0].rfind("RUNNING [##--", 0), 0u) << r.writes[0];
  running.finish();
  // A finished job's stream (progress, job, result) shows nothing.
  Recorder quiet;
  ProgressBar done(quiet.sink(), false);
  done.progress(progress(1e-4, 1e-4), 0.0);
  done.job(job_in(kerf::v1::JobState::SUCCEEDED), 0.0);
  done.finish();
  EXPECT_TRUE(quiet.writes.empty());
}

TEST(ProgressBar, LogGetsAPlainLineAtMostEveryTwoSeconds) {
  Recorder r;
  ProgressBar bar(r.sink(), /*redraw=*/false);
  bar.job(job_in(kerf::v1::JobState::RUNNING), 0.0);    // written: first
  bar.progress(progress(1e-5, 1e-4), 0.5);               // held back
  bar.progress(progress(2e-5, 1e-4), 1.9);               // held back
  bar.progress(progress(3e-5, 1e-4), 2.1);               // written
  bar.progress(progress(4e-5, 1e-4), 3.0);               // held back
  bar.job(job_in(kerf::v1::JobState::SUCCEEDED), 3.1);   // a change of state: written
  bar.finish();                                          // nothing held back
  ASSERT_EQ(r.writes.size(), 3u);
  EXPECT_EQ(r.writes[0].rfind("RUNNING  t 0 s", 0), 0u) << r.writes[0];
  EXPECT_NE(r.writes[1].find("t 3e-05/0.0001 s"), std::string::npos) << r.writes[1];
  EXPECT_EQ(r.writes[2].rfind("SUCCEEDED [########", 0), 0u) << r.writes[2];
  EXPECT_NE(r.writes[2].find("t 4e-05/0.0001 s"), std::string::npos) << r.writes[2];
  for (const std::string& w : r.writes) {
    EXPECT_EQ(w.back(), '\n');
    EXPECT_EQ(w.find('\r'), std::string::npos);
  }
}

TEST(ProgressBar, LogGetsTheLastProgressAtTheEnd) {
  Recorder r;
  ProgressBar bar(r.sink(), /*redraw=*/false);
  bar.job(job_in(kerf::v1::JobState::RUNNING), 0.0);
  bar.progress(progress(5e-5, 1e-4), 0.5);  // held back
  bar.finish();
  ASSERT_EQ(r.writes.size(), 2u);
  EXPECT_NE(r.writes[1].find("t 5e-05/0.0001 s"), std::string::npos);
}

TEST(ProgressBar, AJobFinishedBeforeTheWatchShowsNoProgress) {
  Recorder r;
  ProgressBar tty(r.sink(), true);
  tty.job(job_in(kerf::v1::JobState::SUCCEEDED), 0.0);
  tty.finish();
  ProgressBar log(r.sink(), false);
  log.job(job_in(kerf::v1::JobState::CANCELLED), 0.0);
  log.finish();
  EXPECT_TRUE(r.writes.empty());
}

TEST(ProgressBar, NothingWrittenWritesNothingAtTheEnd) {
  Recorder r;
  ProgressBar tty(r.sink(), true);
  tty.finish();
  ProgressBar log(r.sink(), false);
  log.finish();
  EXPECT_TRUE(r.writes.empty());
}

}  // namespace
}  // namespace kerf::client
