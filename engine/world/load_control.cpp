#include "world/load_control.h"

#include <cmath>

namespace kerf {

LoadControl::LoadControl(const std::vector<BodySpec>& bodies, int n) {
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    if (bodies[i].kind != BodyKind::kLoadControlled) continue;
    loads_.push_back({static_cast<size_t>(bodies[i].load_axis) * n + i, bodies[i].load});
  }
}

void LoadControl::add_forces(std::span<double> force) const {
  for (const Load& l : loads_) force[l.dof] += l.force;
}

void LoadControl::begin_step(std::span<const double> q) {
  for (Load& l : loads_) l.q_before = q[l.dof];
}

void LoadControl::tally_work(std::span<const double> q, EnergyLedger& ledger) const {
  for (const Load& l : loads_) {
    const double work = l.force * (q[l.dof] - l.q_before);
    ledger.work_loads += work;
    ledger.throughput += std::abs(work);
    ledger.work_in_magnitude += std::abs(work);
  }
}

}  // namespace kerf
