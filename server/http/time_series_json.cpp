#include "http/time_series_json.h"

#include <cmath>

#include "util/format.h"

namespace kerf::server::http {

namespace {

void append_number(std::string& out, double x) { out += std::isfinite(x) ? format_number(x) : "null"; }
void append_number(std::string& out, std::int64_t n) { out += std::to_string(n); }

template <class Member>
void append_column(std::string& out, const char* name, const std::vector<TimeSample>& samples, Member member) {
  out.append(",\"").append(name).append("\":[");
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if (k > 0) out.push_back(',');
    append_number(out, samples[k].*member);
  }
  out.push_back(']');
}

}  // namespace

std::string time_series_json(const RecordedTimeSeries& series) {
  const std::vector<TimeSample>& s = series.samples;
  std::string out = "{\"count\":" + std::to_string(series.count) + ",\"stride\":" + std::to_string(series.stride);
  out.reserve(out.size() + s.size() * 9 * 24);
  append_column(out, "t", s, &TimeSample::t);
  append_column(out, "steps", s, &TimeSample::steps);
  append_column(out, "surface_position_m", s, &TimeSample::surface_position_m);
  append_column(out, "removal_rate_m_per_s", s, &TimeSample::removal_rate_m_per_s);
  append_column(out, "removal_rate_stderr_m_per_s", s, &TimeSample::removal_rate_stderr_m_per_s);
  append_column(out, "kinetic_j", s, &TimeSample::kinetic_j);
  append_column(out, "energy_residual", s, &TimeSample::energy_residual);
  append_column(out, "wire_y_m", s, &TimeSample::wire_y_m);
  append_column(out, "events", s, &TimeSample::events);
  out.push_back('}');
  return out;
}

}  // namespace kerf::server::http
