#include "http/time_series_json.h"

#include "kerf/json/json_text.h"

namespace kerf::server::http {

namespace {

nlohmann::ordered_json value(double x) { return json_number(x); }
nlohmann::ordered_json value(std::int64_t n) { return n; }

template <class Member>
nlohmann::ordered_json column(const std::vector<TimeSample>& samples, Member member) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const TimeSample& sample : samples) out.push_back(value(sample.*member));
  return out;
}

}  // namespace

std::string time_series_json(const RecordedTimeSeries& series) {
  const std::vector<TimeSample>& s = series.samples;
  nlohmann::ordered_json j = {{"count", series.count}, {"stride", series.stride}};
  j["t"] = column(s, &TimeSample::t);
  j["steps"] = column(s, &TimeSample::steps);
  j["surface_position_m"] = column(s, &TimeSample::surface_position_m);
  j["removal_rate_m_per_s"] = column(s, &TimeSample::removal_rate_m_per_s);
  j["removal_rate_stderr_m_per_s"] = column(s, &TimeSample::removal_rate_stderr_m_per_s);
  j["kinetic_j"] = column(s, &TimeSample::kinetic_j);
  j["energy_residual"] = column(s, &TimeSample::energy_residual);
  j["wire_y_m"] = column(s, &TimeSample::wire_y_m);
  j["events"] = column(s, &TimeSample::events);
  return json_text(j);
}

}  // namespace kerf::server::http
