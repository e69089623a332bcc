// The live progress of a watched job on stderr. On a terminal one line is redrawn in place
// (\r); into a file or a pipe (CI logs) plain lines are written, at most one per
// `plain_interval_s` of wall time plus one per change of state, so a long run does not
// flood the log. Time is passed in, so that the throttling is tested without sleeping.
#pragma once

#include <functional>
#include <string>
#include <string_view>

#include "kerf/v1/service.pb.h"

namespace kerf::client {

// "RUNNING [#########-----------]  45.2%  t 4.52e-05/0.0001 s  rr 9.2e-05 +- 4.8e-05 m/s
//  events 7  steps 1234567" (one line). Without a target the bar and the percent are left
// out; without an error estimate yet (stderr 0) so is the "+-" part.
std::string format_progress_line(kerf::v1::JobState::Value state,
                                 const kerf::v1::Progress& progress);

class ProgressBar {
 public:
  using Sink = std::function<void(std::string_view)>;

  // `redraw`: stderr is a terminal, `width` its columns (0: unknown). A redrawn line is cut
  // to fit, since a line that wraps cannot be redrawn with \r.
  ProgressBar(Sink sink, bool redraw, double plain_interval_s = 2.0, size_t width = 0);

  // A job event: its state (and the progress it carries).
  void job(const kerf::v1::Job& job, double now_s);
  void progress(const kerf::v1::Progress& progress, double now_s);
  // The stream ended: ends the redrawn line, or writes the last progress if it was held back.
  void finish();

 private:
  void show(double now_s, bool force);

  Sink sink_;
  bool redraw_;
  double plain_interval_s_;
  size_t width_;
  kerf::v1::JobState::Value state_ = kerf::v1::JobState::UNKNOWN;
  kerf::v1::Progress progress_;
  std::string last_written_;
  double last_written_s_ = 0.0;
  bool written_ = false;
  bool held_back_ = false;
};

}  // namespace kerf::client
