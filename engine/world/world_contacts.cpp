// The contact part of the force evaluation: every pair in the list, in a frame centred on
// the smaller body of the pair (overlaps of 1e-11 m next to coordinates of 1e-4 m).
//
// Each pair is settled on its own (its overlap and force: any thread may do it), then the
// forces and the ledger are summed on one thread in pair order, as a serial loop would: the
// result is the same to the bit for any number of threads.
//
// Contacts under the plastic surface law are evaluated after the others, once every one of a
// grain's contacts with the surface is known: their elastic stiffness is shared out over the
// grain's contact patch by chord (docs/model.md section 2.4), so that a face resting across two
// surface pieces (the convex decomposition cuts the silicon where it is continuous) is as stiff
// as on one.
#include <algorithm>
#include <cmath>
#include <string>

#include "contact/contact_law.h"
#include "geometry/overlap.h"
#include "kerf/util/format.h"
#include "world/step_threads.h"
#include "world/world.h"

namespace kerf {

namespace {

Aabb shifted(const Aabb& b, Vec2 d) { return {b.lo + d, b.hi + d}; }

}  // namespace

// Pairs per chunk of the parallel part: enough that handing out a chunk (one atomic add) is
// lost in its work, few enough that the threads finish together.
constexpr size_t kPairsPerChunk = 64;

template <bool kPeriodic>
void World::settle_pair(ContactPair& p, DeferredOverlap* deferred, PairSums& sums, double dt) {
  const int i = p.i, j = p.j;
  const int n = n_;
  sums.ended = false;
  sums.plastic_law = p.parameters.law == NormalLaw::kPlastic;
  sums.i = i;
  sums.j = j;
  const auto apart = [&](PairSums::Outcome outcome) {
    sums.outcome = outcome;
    if (p.active) {
      sums.ended = true;
      sums.released = release_contact(p);
    }
  };
  double dx = q_[j] - q_[i];
  if constexpr (kPeriodic) dx = options_.window.minimum_image(dx);
  const Vec2 d{dx, q_[n + j] - q_[n + i]};
  // Centre the frame on the smaller body, so that its coordinates keep every digit.
  const bool i_smaller = circumradius_[i] <= circumradius_[j];
  const Vec2 ci = i_smaller ? Vec2{} : -d;
  const Vec2 cj = i_smaller ? d : Vec2{};
  const Aabb box_i = shifted(rotated_box_[i], ci);
  const Aabb box_j = shifted(rotated_box_[j], cj);
  if (!overlaps(box_i, box_j)) return apart(PairSums::Outcome::kBoxesApart);
  // A pair kept apart by its remembered face (most pairs whose boxes overlap) is settled on
  // the shapes as they are, with the frame's offsets added on the fly: no copies.
  if (remembered_face_separates(rotated_shape_[i].vertices(), ci, rotated_shape_[j].vertices(), cj,
                                p.separation)) {
    return apart(PairSums::Outcome::kRememberedApart);
  }
  p.separation.forget_face();
  const PlacedPolygon a{i_smaller ? rotated_shape_[i] : rotated_shape_[i].translated(ci), ci, box_i};
  const PlacedPolygon b{i_smaller ? rotated_shape_[j].translated(cj) : rotated_shape_[j], cj, box_j};
  const Overlap o = compute_overlap(a, b, p.separation);
  if (!o.overlapping()) return apart(PairSums::Outcome::kFoundApart);
  sums.outcome = PairSums::Outcome::kOverlapping;
  // Relative to the smaller body that moves: a grain may press deep into a small fixed piece
  // of the surface (its neighbours carry it), but not into another grain.
  const bool i_moves = !fixed_[i], j_moves = !fixed_[j];
  const double reference_area = i_moves == j_moves ? std::min(area_[i], area_[j]) : (i_moves ? area_[i] : area_[j]);
  sums.fraction = o.area / reference_area;
  // The plastic law's stiffness is shared over the grain's patch: evaluated once it is known.
  if (sums.plastic_law) {
    sums.chord = contact_chord(o);
    *deferred = {ci, cj, o};  // there is a slot: the pair list has plastic-law pairs
    return;
  }
  settle_force(p, o, ci, evaluate_pair(p, o, ci, cj, dt, 1.0), sums, dt);
}

ContactForce World::evaluate_pair(ContactPair& p, const Overlap& o, Vec2 ci, Vec2 cj, double dt,
                                  double stiffness_share) {
  const int i = p.i, j = p.j;
  const int n = n_;
  const BodyMotion ma{ci, {v_[i], v_[n + i]}, v_[2 * n + i]};
  const BodyMotion mb{cj, {v_[j], v_[n + j]}, v_[2 * n + j]};
  return evaluate_contact(o, p.parameters, ma, mb, dt, p.history, stiffness_share);
}

template <bool kPeriodic>
void World::compute_contact_forces() {
  const double dt = priming_ ? 0.0 : time_step_.dt;
  // One thread adds each pair's force to its bodies as it tallies the blocks, in pair order:
  // the sums the gather takes, without its second pass over the pairs.
  const bool add_forces_in_tally = threads_->threads() == 1;
  if (add_forces_in_tally) {
    for (const DofRange& r : moving_dofs_) std::fill(force_.begin() + r.begin, force_.begin() + r.end, 0.0);
  }
  // The parallel part: each pair's overlap, force and tallies, touching nothing but the pair,
  // then each block's tally, on the thread that settled the block.
  sums_.resize(pairs_.size());
  block_tallies_.resize((pairs_.size() + kPairsPerChunk - 1) / kPairsPerChunk);
  // Only scenes with plastic-law pairs (grains on the silicon) keep overlaps for later.
  if (has_plastic_pairs_) deferred_overlaps_.resize(pairs_.size());
  threads_->for_chunks(pairs_.size(), kPairsPerChunk, [&](size_t begin, size_t end) {
    for (size_t k = begin; k < end; ++k) {
      settle_pair<kPeriodic>(pairs_[k], has_plastic_pairs_ ? &deferred_overlaps_[k] : nullptr, sums_[k], dt);
    }
    // One block a chunk, for any thread count: the ledger's sums are the same for all.
    tally_block(begin, end, block_tallies_[begin / kPairsPerChunk], add_forces_in_tally);
  });
  // The serial part, in block order: the tallies into the ledger, and the guard.
  bool problem = false;
  bool plastic = false;
  for (const BlockTally& t : block_tallies_) {
    problem = problem || t.problem;
    plastic = plastic || t.plastic_contacts > 0;
  }
  if (problem) fail_at_first_problem();
  for (const BlockTally& t : block_tallies_) {
    pair_outcomes_.boxes_apart += t.outcomes.boxes_apart;
    pair_outcomes_.remembered_apart += t.outcomes.remembered_apart;
    pair_outcomes_.found_apart += t.outcomes.found_apart;
    pair_outcomes_.overlapping += t.outcomes.overlapping;
    max_overlap_fraction_ = std::max(max_overlap_fraction_, t.max_fraction);
    ledger_.released_at_contact_end += t.released;
    if (!priming_) t.losses.add_to(ledger_);  // the initial state's energies are stored, not tallied
  }
  // The movers' forces, each on the thread whose share holds it (mostly that of its pairs).
  if (!add_forces_in_tally) {
    threads_->for_chunks(movers_.size(), kBodiesPerChunk,
                         [this](size_t begin, size_t end) { gather_contact_forces(begin, end); });
  }
  if (!plastic) return;
  // The plastic-law contacts, in pair order: each grain's patch, then their forces.
  for (size_t block = 0; block < block_tallies_.size(); ++block) {
    if (block_tallies_[block].plastic_contacts == 0) continue;
    const size_t end = std::min(pairs_.size(), (block + 1) * kPairsPerChunk);
    for (size_t k = block * kPairsPerChunk; k < end; ++k) {
      const PairSums& s = sums_[k];
      if (s.outcome != PairSums::Outcome::kOverlapping || !s.plastic_law) continue;
      const int owner = patch_owner(s.i, s.j);
      if (patch_chord_[owner] == 0.0) patch_owners_.push_back(owner);
      patch_chord_[owner] += s.chord;
      deferred_.push_back(k);
    }
  }
  threads_->for_chunks(deferred_.size(), kPairsPerChunk, [&](size_t begin, size_t end) {
    for (size_t m = begin; m < end; ++m) {
      ContactPair& p = pairs_[deferred_[m]];
      const DeferredOverlap& w = deferred_overlaps_[deferred_[m]];
      PairSums& s = sums_[deferred_[m]];
      const double patch = patch_chord_[patch_owner(p.i, p.j)];
      const ContactForce f = evaluate_pair(p, w.overlap, w.ci, w.cj, dt, patch > 0.0 ? s.chord / patch : 1.0);
      settle_force(p, w.overlap, w.ci, f, s, dt);
    }
  });
  for (size_t k : deferred_) add_contact_sums(sums_[k]);
  deferred_.clear();
  for (int owner : patch_owners_) patch_chord_[owner] = 0.0;
  patch_owners_.clear();
}

void World::tally_block(size_t begin, size_t end, BlockTally& t, bool add_forces) {
  t = {};
  for (size_t k = begin; k < end; ++k) {
    const PairSums& s = sums_[k];
    switch (s.outcome) {
      case PairSums::Outcome::kBoxesApart: ++t.outcomes.boxes_apart; break;
      case PairSums::Outcome::kRememberedApart: ++t.outcomes.remembered_apart; break;
      case PairSums::Outcome::kFoundApart: ++t.outcomes.found_apart; break;
      case PairSums::Outcome::kOverlapping: ++t.outcomes.overlapping; break;
    }
    if (s.outcome != PairSums::Outcome::kOverlapping) {
      if (s.ended) t.released += s.released;
      continue;
    }
    t.max_fraction = std::max(t.max_fraction, s.fraction);
    if (overlap_too_deep(s)) t.problem = true;
    if (s.plastic_law) {
      ++t.plastic_contacts;
      continue;
    }
    if (force_not_finite(s)) t.problem = true;
    if (add_forces) add_contact_force(s);
    t.losses.add(s.losses);
  }
}

void World::gather_contact_forces(size_t begin, size_t end) {
  const size_t n = static_cast<size_t>(n_);
  for (size_t m = begin; m < end; ++m) {
    const size_t b = static_cast<size_t>(movers_[m]);
    const int first = body_pair_start_[b], last = body_pair_start_[b + 1];
    // From 0 and in pair order, as a serial loop's force_[b] -= / += over the pairs would:
    // the same bits. A mover with no contact gets 0.
    double fx = 0.0, fy = 0.0, torque = 0.0;
    for (int e = first; e < last; ++e) {
      const PairSums& s = sums_[static_cast<size_t>(body_pairs_[e] >> 1)];
      if (s.outcome != PairSums::Outcome::kOverlapping || s.plastic_law) continue;
      if ((body_pairs_[e] & 1) == 0) {
        fx -= s.force_on_b.x;
        fy -= s.force_on_b.y;
        torque += s.torque_on_a;
      } else {
        fx += s.force_on_b.x;
        fy += s.force_on_b.y;
        torque += s.torque_on_b;
      }
    }
    force_[b] = fx;
    force_[n + b] = fy;
    force_[2 * n + b] = torque;
  }
}

bool World::overlap_too_deep(const PairSums& s) const {
  return options_.stability.enabled && s.fraction > options_.stability.max_overlap_fraction;
}

bool World::force_not_finite(const PairSums& s) const {
  return options_.stability.enabled &&
         !std::isfinite(s.force_on_b.x + s.force_on_b.y + s.torque_on_a + s.torque_on_b);
}

void World::fail_overlap(const PairSums& s) const {
  const int i = s.i, j = s.j;
  fail("overlap",
       "bodies " + std::to_string(i) + " ('" + specs_[i].name + "') and " + std::to_string(j) + " ('" +
           specs_[j].name + "') overlap by " + format_number(s.fraction) +
           " of the smaller moving one's area (limit " + format_number(options_.stability.max_overlap_fraction) + ")",
       std::min(pair_stable_dt(i, j), suggested_dt()));
}

void World::fail_force(const PairSums& s) const {
  const int i = s.i, j = s.j;
  fail("non-finite contact force",
       "the contact of bodies " + std::to_string(i) + " ('" + specs_[i].name + "') and " + std::to_string(j) +
           " ('" + specs_[j].name + "') gives a non-finite force",
       pair_stable_dt(i, j));
}

void World::fail_at_first_problem() {
  // As the serial loop met them: the deepest overlap so far is that of the pairs before.
  for (size_t k = 0; k < sums_.size(); ++k) {
    const PairSums& s = sums_[k];
    if (s.outcome != PairSums::Outcome::kOverlapping) continue;
    max_overlap_fraction_ = std::max(max_overlap_fraction_, s.fraction);
    if (overlap_too_deep(s)) fail_overlap(s);
    if (!s.plastic_law && force_not_finite(s)) fail_force(s);
  }
}

int World::patch_owner(int i, int j) const {
  // The body that moves: the grain on the fixed surface (between two free bodies, the second).
  return fixed_[j] ? i : j;
}

void World::add_contact_sums(const PairSums& s) {
  if (force_not_finite(s)) fail_force(s);
  add_contact_force(s);
  if (!priming_) s.losses.add_to(ledger_);  // the initial state's energies are stored, not tallied
}

void World::add_contact_force(const PairSums& s) {
  const int i = s.i, j = s.j;
  const int n = n_;
  // A fixed body's force is never read (it does not move), so it is not summed: its entries
  // stay 0.
  if (!fixed_[i]) {
    force_[i] -= s.force_on_b.x;
    force_[n + i] -= s.force_on_b.y;
    force_[2 * n + i] += s.torque_on_a;
  }
  if (!fixed_[j]) {
    force_[j] += s.force_on_b.x;
    force_[n + j] += s.force_on_b.y;
    force_[2 * n + j] += s.torque_on_b;
  }
}

template void World::compute_contact_forces<true>();
template void World::compute_contact_forces<false>();

void World::settle_force(ContactPair& p, const Overlap& o, Vec2 ci, const ContactForce& f, PairSums& sums,
                         double dt) const {
  sums.force_on_b = f.force_on_b;
  sums.torque_on_a = f.torque_on_a;
  sums.torque_on_b = f.torque_on_b;
  // Stored normal energy: the work done against the elastic force by the relative normal
  // motion at the contact point, by the trapezoid rule in time. What is left when the contact
  // ends (the area law is not exactly conservative when bodies turn or slide) is accounted as
  // released, not lost; what the integrator gets wrong shows in the balance residual.
  const double power = f.normal_elastic * f.approach_speed;
  if (priming_) {
    // The initial state: estimate the energy of an existing overlap as 1/2 F x (mean depth,
    // area / chord), exact for a flat face.
    const double chord = contact_chord(o);
    p.stored_normal = chord > 0.0 ? 0.5 * f.normal_elastic * o.area / chord : 0.0;
    p.last_elastic_power = power;
    sums.losses = {};
  } else {
    p.stored_normal += 0.5 * (power + (p.active ? p.last_elastic_power : 0.0)) * dt;
    p.last_elastic_power = power;
    // What yielding took of that work is not stored: it is the plastic law's dissipation.
    p.stored_normal -= f.plastic_work;

    // Normal dashpot (and the clamp, which also removes elastic force while separating).
    const double normal_loss = (f.normal_force - f.normal_elastic) * f.approach_speed * dt;
    // Tangential: spring energy is a state; what the force extracts beyond it is lost, to the
    // dashpot while sticking and to friction while sliding.
    const double k_t = f.tangential_stiffness;
    const double s = p.history.tangential_displacement;
    const double spring = 0.5 * k_t * s * s;
    double dashpot_loss = 0.0, friction_loss = 0.0;
    if (f.sliding) {
      friction_loss = -f.tangential_force * f.sliding_velocity * dt - (spring - p.stored_tangential);
    } else {
      dashpot_loss = f.tangential_damping * f.sliding_velocity * f.sliding_velocity * dt;
    }
    p.stored_tangential = spring;
    sums.losses = {f.plastic_work, normal_loss, dashpot_loss, friction_loss,
                   std::abs(normal_loss) + dashpot_loss + std::abs(friction_loss) + f.plastic_work};
  }
  p.active = true;
  p.last_area = o.area;
  p.last_point = o.centroid - ci;
  p.last_normal = o.normal;
  p.last_normal_force = f.normal_force;
  p.last_normal_elastic = f.normal_elastic;
  p.last_tangential_force = f.tangential_force;
  p.last_sliding = f.sliding;
}

double World::release_contact(ContactPair& p) {
  const double released = p.stored_normal + p.stored_tangential;
  p.active = false;
  p.history = {};
  p.stored_normal = p.stored_tangential = 0.0;
  p.last_elastic_power = 0.0;
  return released;
}

void World::end_contact(ContactPair& p) { ledger_.released_at_contact_end += release_contact(p); }

std::vector<ContactReport> World::contacts() const {
  std::vector<ContactReport> out;
  for (const ContactPair& p : pairs_) {
    if (!p.active) continue;
    out.push_back({p.i, p.j, p.last_area, position(p.i) + p.last_point, p.last_normal,
                   p.last_normal_force, p.last_tangential_force, p.last_sliding});
  }
  return out;
}

}  // namespace kerf
