// The queryable columns of the results table: which scene path or metric each holds, its SQL
// name (dots become underscores; the metric sim_time_s and the scene's run.sim_time_s are
// distinct columns) and how its value is read from a result. One fixed table, so that a Range
// names a column only through it and no field name from a request ever reaches SQL text.
// Internal to kerf_store.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "kerf/v1/service.pb.h"

namespace kerf::store::detail {

using ColumnValue = std::variant<std::int64_t, double, std::string>;

struct ResultColumn {
  const char* field;   // as a Range names it: a scene path or a RunResult metric
  const char* column;  // the results table's column
  bool in_ranges;      // false for text columns (grit: QueryResultsRequest.grits; integrator)
  ColumnValue (*value)(const kerf::v1::Scene& scene, const kerf::v1::RunResult& result);
};

// In the order of the results table's columns.
const std::vector<ResultColumn>& result_columns();

// The column a Range may name as `field`, or nullptr.
const ResultColumn* range_column(std::string_view field);

// The field names a Range may use, in table order.
std::vector<std::string> range_fields();

}  // namespace kerf::store::detail
