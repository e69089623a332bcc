// The Preston coefficient kp = rr / (p0 * v_wire) (docs/model.md section 7), m^2/N: the removal
// rate per unit of pressure times sliding speed. The paper finds ~50 um^2/N = 5e-11 m^2/N.
//
// Error propagation, to first order, with independent errors:
//     se(kp)^2 = (se(rr) / (p0 v))^2 + kp^2 ((se(p0)/p0)^2 + (se(v)/v)^2).
// In a simulation p0 and v_wire are prescribed, so their relative errors default to 0 and
// se(kp) = se(rr) / (p0 v): kp has rr's relative error. The absolute form above stays finite
// for rr = 0 (no removal), where a relative error would not.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "measure/removal_rate.h"
#include "kerf/util/format.h"

namespace kerf {

inline constexpr double kSquareMicrometresPerSquareMetre = 1e12;

struct PrestonCoefficient {
  double value_m2_per_N = 0.0;
  double standard_error_m2_per_N = 0.0;
  double relative_error = 0.0;  // standard_error / |value| (infinite for a zero value)

  double value_um2_per_N() const { return value_m2_per_N * kSquareMicrometresPerSquareMetre; }
  double standard_error_um2_per_N() const {
    return standard_error_m2_per_N * kSquareMicrometresPerSquareMetre;
  }
};

// rr and se(rr) in m/s, p0 in Pa (> 0), the wire's speed in m/s (> 0: pass |v_wire|), and
// the relative standard errors of p0 and v (>= 0). Throws std::invalid_argument naming the
// argument otherwise. A NaN rr or se(rr) (an estimate without enough data) gives NaN.
inline PrestonCoefficient preston_coefficient(double rate_m_per_s,
                                              double rate_standard_error_m_per_s,
                                              double pressure_pa, double wire_speed_m_per_s,
                                              double pressure_relative_error = 0.0,
                                              double speed_relative_error = 0.0) {
  const auto require = [](bool ok, const char* what, double value, const char* rule) {
    if (!ok) {
      throw std::invalid_argument(std::string("preston_coefficient: ") + what + " = " +
                                  format_number(value) + " " + rule);
    }
  };
  require(std::isfinite(pressure_pa) && pressure_pa > 0.0, "pressure", pressure_pa,
          "Pa must be finite and positive");
  require(std::isfinite(wire_speed_m_per_s) && wire_speed_m_per_s > 0.0, "wire speed",
          wire_speed_m_per_s, "m/s must be finite and positive");
  require(!(rate_standard_error_m_per_s < 0.0), "rate standard error",
          rate_standard_error_m_per_s, "m/s must not be negative");
  require(std::isfinite(pressure_relative_error) && pressure_relative_error >= 0.0,
          "pressure relative error", pressure_relative_error, "must be finite and >= 0");
  require(std::isfinite(speed_relative_error) && speed_relative_error >= 0.0,
          "speed relative error", speed_relative_error, "must be finite and >= 0");

  const double scale = pressure_pa * wire_speed_m_per_s;
  PrestonCoefficient kp;
  kp.value_m2_per_N = rate_m_per_s / scale;
  const double from_rate = rate_standard_error_m_per_s / scale;
  const double inputs2 = pressure_relative_error * pressure_relative_error +
                         speed_relative_error * speed_relative_error;
  kp.standard_error_m2_per_N =
      std::sqrt(from_rate * from_rate + kp.value_m2_per_N * kp.value_m2_per_N * inputs2);
  kp.relative_error = kp.value_m2_per_N == 0.0
                          ? std::numeric_limits<double>::infinity()
                          : kp.standard_error_m2_per_N / std::abs(kp.value_m2_per_N);
  return kp;
}

// From a removal-rate estimate (use RemovalRateEstimator::batch_means()).
inline PrestonCoefficient preston_coefficient(const RemovalRateEstimate& rate, double pressure_pa,
                                              double wire_speed_m_per_s) {
  return preston_coefficient(rate.rate_m_per_s, rate.standard_error_m_per_s, pressure_pa,
                             wire_speed_m_per_s);
}

}  // namespace kerf
