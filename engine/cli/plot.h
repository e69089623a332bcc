// Plots are drawn by the Python package (matplotlib), run with an interpreter that has
// Debian's python3-matplotlib: KERF_PYTHON if set, else /usr/bin/python3 (the python3 first
// on PATH may be another interpreter without Debian's packages).
#pragma once

#include <string>
#include <vector>

namespace kerf::cli {

// Runs `python -m module args...` with the kerf package on PYTHONPATH (KERF_PYTHONPATH, else
// the one installed with kerf-sim, else the checkout of its build tree). Returns "" on
// success, else why there is no plot.
std::string plot_with_python(const std::string& module, const std::vector<std::string>& args);

}  // namespace kerf::cli
