#include "service/worker_result_check.h"

#include <google/protobuf/util/message_differencer.h>

#include <exception>
#include <stdexcept>

#include "kerf/io/run_record.h"
#include "kerf/run/run_messages.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/canonical_json.h"
#include "service/service_error.h"

namespace kerf::server {

std::string check_worker_result(const kerf::v1::Job& job, const std::string& record_path,
                                const kerf::v1::RunResult& reported) {
  RecordedCheckpoint recorded;
  try {
    recorded = read_recorded_checkpoint(record_path);
  } catch (const std::exception& e) {
    return "the worker's record does not read back: " + bounded_message(e.what());
  }
  if (recorded.scene != canonical_json(job.scene())) {
    return "the worker's record holds another scene than the job's";
  }
  // The replay ends where the reported run did: at its simulated time, so that a checkpoint
  // taken there is restored and not stepped (the end time is no part of the physics, of the
  // measures or of the digest), and within a wall time and steps that bound a checkpoint from
  // earlier.
  kerf::v1::Scene scene = job.scene();
  scene.mutable_run()->set_sim_time_s(reported.sim_time_s());
  scene.mutable_run()->set_wall_time_limit_s(kMostReplayWallS);
  RunControl control;
  control.resume_from = std::move(recorded.bytes);
  control.max_steps = reported.steps();
  kerf::v1::RunResult replayed;
  try {
    if (!(reported.sim_time_s() > 0.0)) throw std::invalid_argument("the reported sim_time_s is not positive");
    replayed = to_message(run_scene(scene, control));
  } catch (const std::exception& e) {
    return "the worker's record ends in a checkpoint the server cannot restore: " + bounded_message(e.what());
  }
  kerf::v1::RunResult expected = reported;
  expected.clear_wall_s();
  replayed.clear_wall_s();
  // Why the run stopped (a target reached, an interrupt, the guard) is the run's to say: the
  // replay only reached the same end.
  if (replayed.stop_reason() == "sim_time") {
    replayed.set_stop_reason(reported.stop_reason());
    if (reported.has_error()) {
      replayed.set_error(reported.error());
    } else {
      replayed.clear_error();
    }
  }
  *replayed.mutable_scene() = job.scene();  // the reported scene must be the job's too
  // Warnings are words about how the run went (a resume whose earlier record did not read
  // back), which a replay from the last checkpoint cannot repeat; every number is compared.
  expected.clear_warnings();
  replayed.clear_warnings();
  std::string differences;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&differences);
  if (!differencer.Compare(expected, replayed)) {
    return "the reported result is not the one the worker's record ends in: " + echoed(differences, 400);
  }
  return {};
}

}  // namespace kerf::server
