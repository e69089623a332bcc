#include "measure/student_t.h"

#include <stdexcept>
#include <string>

#include "kerf/student_t_975_table.h"

namespace kerf {

double student_t_975(int dof) {
  using student_t_table::kDof;
  using student_t_table::kNormal975;
  using student_t_table::kT975;
  if (dof < 1) {
    throw std::invalid_argument("student_t_975: degrees of freedom = " + std::to_string(dof) +
                                " must be 1 or more");
  }
  // The quantile is nearly linear in 1/dof (its Cornish-Fisher expansion starts z + g1/dof):
  // interpolate there, with the normal quantile as the entry at 1/dof = 0.
  const double x = 1.0 / dof;
  for (std::size_t i = 0; i < kDof.size(); ++i) {
    if (kDof[i] == dof) return kT975[i];
    if (kDof[i] > dof) {
      const double x0 = 1.0 / kDof[i - 1], x1 = 1.0 / kDof[i];
      return kT975[i] + (x - x1) / (x0 - x1) * (kT975[i - 1] - kT975[i]);
    }
  }
  const double x0 = 1.0 / kDof.back();
  return kNormal975 + x / x0 * (kT975.back() - kNormal975);
}

}  // namespace kerf
