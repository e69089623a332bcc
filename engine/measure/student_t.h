#pragma once

// The 0.975 quantile of Student's t (a two-sided 95 % interval), from kerf's one table
// (clients/python/kerf/student_t_975.json, compiled in at build time), which kerf.fit and the
// dashboard read as well, so that an interval is the same number in every part of kerf.
// docs/engine.md "Student's t".

namespace kerf {

// For `dof` >= 1 degrees of freedom: the table's value at a tabulated dof; between entries
// and beyond the last, linear in 1/dof (towards the normal quantile at 1/dof = 0), within
// 2e-5 of the exact quantile. Throws std::invalid_argument for dof < 1.
double student_t_975(int dof);

}  // namespace kerf
