#include "progress_bar.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "job_outcome.h"
#include "number_format.h"

namespace kerf::client {

namespace {

constexpr int kBarWidth = 20;

}  // namespace

std::string format_progress_line(kerf::v1::JobState::Value state,
                                 const kerf::v1::Progress& p) {
  std::string line = kerf::v1::JobState::Value_Name(state);
  const double target = p.target_sim_time_s();
  const bool has_target = target > 0.0 && std::isfinite(p.sim_time_s());
  if (has_target) {
    const double fraction = std::clamp(p.sim_time_s() / target, 0.0, 1.0);
    const int filled = static_cast<int>(std::floor(fraction * kBarWidth));
    line.append(" [").append(filled, '#').append(kBarWidth - filled, '-').append("]");
    char percent[16];
    std::snprintf(percent, sizeof(percent), " %5.1f%%", 100.0 * fraction);
    line.append(percent);
  }
  line.append("  t ").append(compact(p.sim_time_s()));
  if (has_target) line.append("/").append(compact(target));
  line.append(" s  rr ").append(compact(p.removal_rate_m_per_s()));
  if (p.removal_rate_stderr_m_per_s() > 0.0) {
    line.append(" +- ").append(compact(p.removal_rate_stderr_m_per_s()));
  }
  line.append(" m/s  events ").append(shortest(p.removal_events()));
  line.append("  steps ").append(shortest(p.steps()));
  return line;
}

ProgressBar::ProgressBar(Sink sink, bool redraw, double plain_interval_s, size_t width)
    : sink_(std::move(sink)), redraw_(redraw), plain_interval_s_(plain_interval_s), width_(width) {}

void ProgressBar::job(const kerf::v1::Job& job, double now_s) {
  const bool changed = job.state() != state_;
  state_ = job.state();
  if (job.has_progress()) progress_ = job.progress();
  // A job finished before we came (a cached result) has no progress to show: the report
  // that follows says everything.
  if (!written_ && is_finished(state_)) return;
  show(now_s, changed);
}

void ProgressBar::progress(const kerf::v1::Progress& progress, double now_s) {
  progress_ = progress;
  // Before the first job event the state is unknown (a server may send the latest progress
  // first); the job event shows it, or hides it for a job that had already finished.
  if (state_ == kerf::v1::JobState::UNKNOWN) return;
  show(now_s, false);
}

void ProgressBar::show(double now_s, bool force) {
  const std::string line = format_progress_line(state_, progress_);
  if (redraw_) {
    // \x1b[K clears what a longer previous line left behind.
    std::string text = "\r";
    // One column spare: a line that fills the last column makes some terminals wrap.
    text.append(width_ > 1 ? line.substr(0, width_ - 1) : line).append("\x1b[K");
    sink_(text);
    last_written_ = line;
    written_ = true;
    return;
  }
  if (!force && written_ && now_s - last_written_s_ < plain_interval_s_) {
    held_back_ = line != last_written_;
    return;
  }
  if (line == last_written_) return;
  std::string text = line;
  text.push_back('\n');
  sink_(text);
  last_written_ = line;
  last_written_s_ = now_s;
  written_ = true;
  held_back_ = false;
}

void ProgressBar::finish() {
  if (redraw_) {
    if (written_) sink_("\n");
    written_ = false;
    return;
  }
  if (held_back_) {
    std::string text = format_progress_line(state_, progress_);
    text.push_back('\n');
    sink_(text);
    held_back_ = false;
  }
}

}  // namespace kerf::client
