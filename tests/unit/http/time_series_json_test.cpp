#include "http/time_series_json.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace kerf::server::http {
namespace {

// The text between `"name":[` and the next `]`.
std::string column(const std::string& json, const std::string& name) {
  const std::string key = "\"" + name + "\":[";
  const std::size_t at = json.find(key);
  if (at == std::string::npos) return "<missing>";
  const std::size_t from = at + key.size();
  return json.substr(from, json.find(']', from) - from);
}

TEST(TimeSeriesJson, ColumnsCarryTheRecordsBitsAndNonFiniteAsNull) {
  RecordedTimeSeries series;
  series.count = 7;
  series.stride = 3;
  TimeSample a, b;
  a.t = 0.1 + 0.2;  // 0.30000000000000004: all 17 digits are needed to read it back
  a.steps = 9'007'199'254'740'991;  // 2^53 - 1, exact in a JSON reader's double
  a.removal_rate_m_per_s = 1.2345678901234567e-9;
  a.energy_residual = std::numeric_limits<double>::quiet_NaN();
  b.t = 1e-300;
  b.removal_rate_stderr_m_per_s = std::numeric_limits<double>::infinity();
  b.surface_position_m = -0.0;
  b.events = 42;
  series.samples = {a, b};
  const std::string json = time_series_json(series);
  EXPECT_EQ(json.rfind("{\"count\":7,\"stride\":3,", 0), 0u) << json;
  EXPECT_EQ(json.back(), '}');
  const std::string t = column(json, "t");
  const std::size_t comma = t.find(',');
  EXPECT_EQ(std::strtod(t.substr(0, comma).c_str(), nullptr), a.t) << t;
  EXPECT_EQ(std::strtod(t.substr(comma + 1).c_str(), nullptr), b.t) << t;
  EXPECT_EQ(column(json, "steps"), "9007199254740991,0");
  EXPECT_EQ(std::strtod(column(json, "removal_rate_m_per_s").c_str(), nullptr), a.removal_rate_m_per_s);
  EXPECT_EQ(column(json, "energy_residual"), "null,0.0");  // a double keeps its point
  EXPECT_EQ(column(json, "removal_rate_stderr_m_per_s"), "0.0,null");
  EXPECT_EQ(column(json, "events"), "0,42");
  for (const char* name : {"surface_position_m", "kinetic_j", "wire_y_m"}) {
    EXPECT_NE(column(json, name), "<missing>") << name;
  }
  EXPECT_EQ(json.find("nan"), std::string::npos) << json;
  EXPECT_EQ(json.find("inf"), std::string::npos) << json;
}

TEST(TimeSeriesJson, NoRowsGiveEmptyColumns) {
  const std::string json = time_series_json({});
  EXPECT_EQ(json, "{\"count\":0,\"stride\":1,\"t\":[],\"steps\":[],\"surface_position_m\":[],"
                  "\"removal_rate_m_per_s\":[],\"removal_rate_stderr_m_per_s\":[],\"kinetic_j\":[],"
                  "\"energy_residual\":[],\"wire_y_m\":[],\"events\":[]}");
}

}  // namespace
}  // namespace kerf::server::http
