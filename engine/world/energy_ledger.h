// Where the energy of a run went, after LAMMPS' polygon pair style: energy in (initial,
// prescribed motion, loads, fluid) = energy now (kinetic, stored in contacts) + energy lost
// (normal damping, tangential dashpot, friction, plastic indentation, springs released when
// contacts end).
// The balance residual, relative to the energy that passed through, measures the
// integration error: it is a first-class output of every run.
#pragma once

#include <algorithm>
#include <cmath>

namespace kerf {

struct EnergyLedger {
  // Accumulated over the run, J.
  double work_prescribed = 0.0;   // done on the system by prescribed velocities
  double work_loads = 0.0;        // done by constant loads (the wire's lapping force)
  double work_fluid = 0.0;        // done by the fluid (drag, lift, torque)
  double damping_normal = 0.0;    // dissipated by the normal dashpot
  double damping_tangential = 0.0;  // dissipated by the tangential dashpot while sticking
  double friction = 0.0;          // dissipated by Coulomb sliding
  double plastic = 0.0;           // dissipated by plastic indentation (the surface law)
  double released_at_contact_end = 0.0;  // spring energy left in contacts that ended
  double throughput = 0.0;        // sum of |work in| and losses: the scale of the residual
  double work_in_magnitude = 0.0; // sum of |work in| alone: what the stability guard allows

  // State, J (set by World::energy()).
  double initial = 0.0;           // kinetic + stored at t = 0
  double kinetic = 0.0;           // of the free degrees of freedom
  double stored_normal = 0.0;     // work done against the elastic normal forces of live contacts
  double stored_tangential = 0.0; // 1/2 k_t s^2 of live contacts

  double energy_in() const { return initial + work_prescribed + work_loads + work_fluid; }
  double energy_out() const {
    return kinetic + stored_normal + stored_tangential + damping_normal + damping_tangential +
           friction + plastic + released_at_contact_end;
  }
  double residual() const { return energy_out() - energy_in(); }
  double relative_residual() const {
    const double scale = std::max(throughput + std::abs(initial), 1e-300);
    return residual() / scale;
  }
};

// What contacts add to the ledger's losses: one pair's in one step, or a block of pairs'
// summed (world_contacts.cpp). `throughput` is their share of the ledger's throughput.
struct ContactLosses {
  double plastic = 0.0, damping_normal = 0.0, damping_tangential = 0.0, friction = 0.0;
  double throughput = 0.0;  // |normal dashpot| + tangential dashpot + |friction| + plastic

  void add(const ContactLosses& o) {
    plastic += o.plastic;
    damping_normal += o.damping_normal;
    damping_tangential += o.damping_tangential;
    friction += o.friction;
    throughput += o.throughput;
  }
  void add_to(EnergyLedger& ledger) const {
    ledger.plastic += plastic;
    ledger.damping_normal += damping_normal;
    ledger.damping_tangential += damping_tangential;
    ledger.friction += friction;
    ledger.throughput += throughput;
  }
};

}  // namespace kerf
