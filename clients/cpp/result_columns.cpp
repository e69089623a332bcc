#include "result_columns.h"

namespace kerf::client {

namespace {

Cell text(std::string s) {
  Cell c;
  c.kind = Cell::kText;
  c.text = std::move(s);
  return c;
}

Cell real(double x) {
  Cell c;
  c.kind = Cell::kReal;
  c.real = x;
  return c;
}

Cell integer(std::int64_t x) {
  Cell c;
  c.kind = Cell::kInteger;
  c.integer = x;
  return c;
}

using Row = kerf::v1::ResultRow;

}  // namespace

const std::vector<ResultColumn>& result_columns() {
  // The row's scene is resolved (every default written out), so a missing scene field means
  // a server that did not send it: shown empty, not as a made-up default.
  static const std::vector<ResultColumn> columns = {
      {"hash", "hash", [](const Row& r) { return text(r.hash()); }},
      {"model_version", "", [](const Row& r) { return text(r.model_version()); }},
      {"job_id", "", [](const Row& r) { return text(r.job_id()); }},
      {"grains.grit", "grit",
       [](const Row& r) { return r.scene().grains().has_grit() ? text(r.scene().grains().grit()) : Cell{}; }},
      {"grains.count", "grains",
       [](const Row& r) {
         return r.scene().grains().has_count() ? integer(r.scene().grains().count()) : Cell{};
       }},
      {"wire.speed_m_per_s", "speed m/s",
       [](const Row& r) {
         return r.scene().wire().has_speed_m_per_s() ? real(r.scene().wire().speed_m_per_s()) : Cell{};
       }},
      {"wire.pressure_pa", "pressure Pa",
       [](const Row& r) {
         return r.scene().wire().has_pressure_pa() ? real(r.scene().wire().pressure_pa()) : Cell{};
       }},
      {"sim_time_s", "sim time s", [](const Row& r) { return real(r.result().sim_time_s()); }},
      {"removal_rate_m_per_s", "rate m/s",
       [](const Row& r) { return real(r.result().removal_rate_m_per_s()); }},
      {"removal_rate_stderr_m_per_s", "+- m/s",
       [](const Row& r) { return real(r.result().removal_rate_stderr_m_per_s()); }},
      {"rz_m", "Rz m", [](const Row& r) { return real(r.result().rz_m()); }},
      {"preston_m2_per_n", "Preston m2/N",
       [](const Row& r) { return real(r.result().preston_m2_per_n()); }},
      {"removal_events", "events", [](const Row& r) { return integer(r.result().removal_events()); }},
      {"wall_s", "wall s", [](const Row& r) { return real(r.result().wall_s()); }},
      {"finished_unix_s", "", [](const Row& r) { return real(r.finished_unix_s()); }},
      {"host", "", [](const Row& r) { return text(r.host()); }},
      {"artifact_bytes", "", [](const Row& r) { return integer(r.artifact_bytes()); }},
  };
  return columns;
}

}  // namespace kerf::client
