#include "world/load_control.h"

#include <cmath>

namespace kerf {

LoadControl::LoadControl(const std::vector<BodySpec>& bodies, int n) {
  for (int i = 0; i < static_cast<int>(bodies.size()); ++i) {
    if (bodies[i].kind != BodyKind::kLoadControlled) continue;
    loads_.push_back({static_cast<size_t>(bodies[i].load_axis) * n + i, bodies[i].load});
  }
}

void LoadControl::add_forces(std::span<const double> /*q*/, std::span<const double> v,
                             std::span<double> force, double dt, EnergyLedger& ledger) const {
  for (const Load& l : loads_) {
    force[l.dof] += l.force;
    const double work = l.force * v[l.dof] * dt;
    ledger.work_loads += work;
    ledger.throughput += std::abs(work);
    ledger.work_in_magnitude += std::abs(work);
  }
}

}  // namespace kerf
