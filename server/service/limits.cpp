#include "service/limits.h"

#include <string>

#include "service/service_error.h"
#include "kerf/util/format.h"

namespace kerf::server {

namespace {

[[noreturn]] void refuse(const std::string& field, double value, const std::string& limit) {
  std::string message = field;
  message.append(" = ").append(format_number(value)).append(" is over this server's limit: ").append(limit);
  throw ServiceError(ErrorKind::kOverLimit, message);
}

void check_snapshot_rate(const std::string& field, double interval_s, double sim_time_s, double max_snapshots) {
  if (interval_s > 0.0 && sim_time_s / interval_s > max_snapshots) {
    refuse(field, interval_s,
           "at least run.sim_time_s / " + format_number(max_snapshots) + " = " +
               format_number(sim_time_s / max_snapshots) + " s (" + format_number(max_snapshots) +
               " snapshots a run)");
  }
}

}  // namespace

void check_limits(const kerf::v1::Scene& scene, double stream_snapshot_interval_s, const ServerLimits& limits) {
  if (scene.grains().count() > limits.max_grains) {
    refuse("grains.count", scene.grains().count(), "at most " + std::to_string(limits.max_grains));
  }
  const double sim_time = scene.run().sim_time_s();
  if (sim_time > limits.max_sim_time_s) {
    refuse("run.sim_time_s", sim_time, "at most " + format_number(limits.max_sim_time_s) + " s");
  }
  check_snapshot_rate("output.snapshot_interval_s", scene.output().snapshot_interval_s(), sim_time,
                      limits.max_snapshots);
  check_snapshot_rate("snapshot_interval_s", stream_snapshot_interval_s, sim_time, limits.max_snapshots);
  if (scene.output().progress_interval_s() < limits.min_progress_interval_s) {
    refuse("output.progress_interval_s", scene.output().progress_interval_s(),
           "at least " + format_number(limits.min_progress_interval_s) + " s");
  }
}

}  // namespace kerf::server
