// A run record's time series (io/run_record.h) as the gateway's JSON: one array per column,
// named as the record's datasets, plus the record's row count and the thinning stride.
//
//   {"count": 3000, "stride": 31, "t": [...], "steps": [...], "surface_position_m": [...],
//    "removal_rate_m_per_s": [...], "removal_rate_stderr_m_per_s": [...], "kinetic_j": [...],
//    "energy_residual": [...], "wire_y_m": [...], "events": [...]}
//
// Numbers are the shortest text that reads back as the same double, a double keeping its
// point ("0.0"), so a client gets the record's bits; integers are JSON numbers, not protobuf's strings (steps stay below 2^53);
// a value that is not finite is null, which JSON has instead.
#pragma once

#include <string>

#include "kerf/io/run_record.h"

namespace kerf::server::http {

std::string time_series_json(const RecordedTimeSeries& series);

}  // namespace kerf::server::http
