#include "store/result_columns.h"

#include <limits>

namespace kerf::store::detail {

namespace {

namespace v1 = kerf::v1;

// The seed is a uint64 and SQLite's integers are int64: a seed past INT64_MAX is kept as a
// REAL, which SQLite orders numerically with the INTEGERs, so ranges stay right (if rounded).
ColumnValue seed_value(std::uint64_t seed) {
  if (seed <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return static_cast<std::int64_t>(seed);
  }
  return static_cast<double>(seed);
}

std::int64_t flag(bool b) { return b ? 1 : 0; }

}  // namespace

const std::vector<ResultColumn>& result_columns() {
  using S = const v1::Scene&;
  using R = const v1::RunResult&;
  static const std::vector<ResultColumn> columns = {
      // The scene.
      {"seed", "seed", true, [](S s, R) -> ColumnValue { return seed_value(s.seed()); }},
      {"window.length_um", "window_length_um", true, [](S s, R) -> ColumnValue { return s.window().length_um(); }},
      {"grains.count", "grains_count", true,
       [](S s, R) -> ColumnValue { return std::int64_t{s.grains().count()}; }},
      {"grains.grit", "grains_grit", false, [](S s, R) -> ColumnValue { return s.grains().grit(); }},
      {"wire.speed_m_per_s", "wire_speed_m_per_s", true,
       [](S s, R) -> ColumnValue { return s.wire().speed_m_per_s(); }},
      {"wire.pressure_pa", "wire_pressure_pa", true, [](S s, R) -> ColumnValue { return s.wire().pressure_pa(); }},
      {"slurry.enabled", "slurry_enabled", true, [](S s, R) -> ColumnValue { return flag(s.slurry().enabled()); }},
      {"slurry.viscosity_pa_s", "slurry_viscosity_pa_s", true,
       [](S s, R) -> ColumnValue { return s.slurry().viscosity_pa_s(); }},
      {"fracture.enabled", "fracture_enabled", true,
       [](S s, R) -> ColumnValue { return flag(s.fracture().enabled()); }},
      {"fracture.critical_force_n", "fracture_critical_force_n", true,
       [](S s, R) -> ColumnValue { return s.fracture().critical_force_n(); }},
      {"run.sim_time_s", "run_sim_time_s", true, [](S s, R) -> ColumnValue { return s.run().sim_time_s(); }},
      {"numerics.integrator", "numerics_integrator", false,
       [](S s, R) -> ColumnValue { return v1::Numerics::Integrator::Value_Name(s.numerics().integrator()); }},
      // The result's metrics.
      {"removal_rate_m_per_s", "removal_rate_m_per_s", true,
       [](S, R r) -> ColumnValue { return r.removal_rate_m_per_s(); }},
      {"removal_rate_stderr_m_per_s", "removal_rate_stderr_m_per_s", true,
       [](S, R r) -> ColumnValue { return r.removal_rate_stderr_m_per_s(); }},
      {"rz_m", "rz_m", true, [](S, R r) -> ColumnValue { return r.rz_m(); }},
      {"preston_m2_per_n", "preston_m2_per_n", true, [](S, R r) -> ColumnValue { return r.preston_m2_per_n(); }},
      {"sim_time_s", "sim_time_s", true, [](S, R r) -> ColumnValue { return r.sim_time_s(); }},
      {"steps", "steps", true, [](S, R r) -> ColumnValue { return std::int64_t{r.steps()}; }},
      {"wall_s", "wall_s", true, [](S, R r) -> ColumnValue { return r.wall_s(); }},
      {"removal_events", "removal_events", true, [](S, R r) -> ColumnValue { return std::int64_t{r.removal_events()}; }},
      {"energy_relative_residual", "energy_relative_residual", true,
       [](S, R r) -> ColumnValue { return r.energy_relative_residual(); }},
      {"median_crack_depth_mean_m", "median_crack_depth_mean_m", true,
       [](S, R r) -> ColumnValue { return r.median_crack_depth_mean_m(); }},
      {"median_crack_depth_max_m", "median_crack_depth_max_m", true,
       [](S, R r) -> ColumnValue { return r.median_crack_depth_max_m(); }},
  };
  return columns;
}

const ResultColumn* range_column(std::string_view field) {
  for (const ResultColumn& c : result_columns()) {
    if (c.in_ranges && field == c.field) return &c;
  }
  return nullptr;
}

std::vector<std::string> range_fields() {
  std::vector<std::string> fields;
  for (const ResultColumn& c : result_columns()) {
    if (c.in_ranges) fields.emplace_back(c.field);
  }
  return fields;
}

}  // namespace kerf::store::detail
