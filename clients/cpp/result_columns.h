// The columns of `kerf query`: one definition for the table, the CSV and the JSON rows, so
// that the three agree. A column's field is the name the server's --range accepts (a scene
// path such as wire.speed_m_per_s, or a result metric such as removal_rate_m_per_s).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "kerf/v1/service.pb.h"

namespace kerf::client {

// One value of a row; kMissing for a scene field the row does not set.
struct Cell {
  enum Kind { kMissing, kText, kReal, kInteger };
  Kind kind = kMissing;
  std::string text;
  double real = 0.0;
  std::int64_t integer = 0;
};

struct ResultColumn {
  std::string_view field;   // CSV header and JSON key
  std::string_view title;   // table header; empty: not in the table
  Cell (*value)(const kerf::v1::ResultRow& row);
};

const std::vector<ResultColumn>& result_columns();

}  // namespace kerf::client
