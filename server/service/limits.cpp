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

void check_labels(const google::protobuf::Map<std::string, std::string>& labels, const ServerLimits& limits) {
  if (static_cast<int>(labels.size()) > limits.max_labels) {
    throw ServiceError(ErrorKind::kOverLimit, "labels: " + std::to_string(labels.size()) +
                                                  " of them is over this server's limit: at most " +
                                                  std::to_string(limits.max_labels));
  }
  for (const auto& [key, value] : labels) {
    if (key.empty()) throw ServiceError(ErrorKind::kInvalidArgument, "labels: a label's key is empty; name it");
    if (key.size() > limits.max_label_key_bytes) {
      throw ServiceError(ErrorKind::kOverLimit, "labels: the key '" + echoed(key) + "' is over this server's limit: at most " +
                                                    std::to_string(limits.max_label_key_bytes) + " bytes");
    }
    if (value.size() > limits.max_label_value_bytes) {
      throw ServiceError(ErrorKind::kOverLimit, "labels: the value of '" + echoed(key) +
                                                    "' is over this server's limit: at most " +
                                                    std::to_string(limits.max_label_value_bytes) + " bytes, it has " +
                                                    std::to_string(value.size()));
    }
  }
}

}  // namespace kerf::server
