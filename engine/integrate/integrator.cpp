#include "integrate/integrator.h"

#include <stdexcept>
#include <string>

#include "integrate/gear5.h"
#include "integrate/velocity_verlet.h"

namespace kerf {

std::string_view integrator_name(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kGear5: return "gear5";
    case IntegratorKind::kVelocityVerlet: return "velocity_verlet";
  }
  return "unknown";
}

std::unique_ptr<Integrator> make_integrator(IntegratorKind kind, size_t dofs) {
  switch (kind) {
    case IntegratorKind::kGear5: return std::make_unique<Gear5Integrator>(dofs);
    case IntegratorKind::kVelocityVerlet: return std::make_unique<VelocityVerletIntegrator>(dofs);
  }
  throw std::invalid_argument("make_integrator: unknown integrator kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace kerf
