// The pair list of the world: built from the broad phase with a skin, rebuilt only when a
// body has moved more than half the skin since, carrying every contact's history across.
#include <algorithm>
#include <cmath>
#include <limits>

#include "world/broad_phase.h"
#include "kerf/util/format.h"
#include "world/step_threads.h"
#include "world/world.h"

namespace kerf {

double World::contact_mass(int i) const {
  switch (specs_[i].kind) {
    case BodyKind::kFree: return mass_[i];
    case BodyKind::kLoadControlled: return specs_[i].load_mass > 0.0 ? specs_[i].load_mass : mass_[i];
    case BodyKind::kFixed:
    case BodyKind::kPrescribed: return std::numeric_limits<double>::infinity();
  }
  return mass_[i];
}

PairParameters World::pair_parameters(int i, int j) const {
  // Walls (stiffness_size 0) take the partner grain's size (docs/model.md section 2).
  const double size_i = specs_[i].stiffness_size, size_j = specs_[j].stiffness_size;
  // A wall may also take the grain's contact length, for the same reason.
  const bool partner_i = specs_[i].contact_length_rule == ContactLengthRule::kPartner;
  const bool partner_j = specs_[j].contact_length_rule == ContactLengthRule::kPartner;
  const double a_i = partner_i && !partner_j ? contact_length_[j] : contact_length_[i];
  const double a_j = partner_j && !partner_i ? contact_length_[i] : contact_length_[j];
  // And its depth: the contact line is as long out of plane as the grain is deep.
  const double depth_i = partner_i && !partner_j ? specs_[j].depth : specs_[i].depth;
  const double depth_j = partner_j && !partner_i ? specs_[i].depth : specs_[j].depth;
  const ContactSide a{specs_[i].material, size_i > 0.0 ? size_i : size_j, contact_mass(i), a_i, depth_i};
  const ContactSide b{specs_[j].material, size_j > 0.0 ? size_j : size_i, contact_mass(j), a_j, depth_j};
  return make_pair_parameters(a, b, contact_model_);
}

void World::rebuild_pair_list() {
  // Only active bodies go into the broad phase (a surface's spare slots are most of a wire-saw
  // scene's bodies); `body[k]` maps its indices back. The map is increasing, so the sorted
  // candidate list maps to a sorted list.
  std::vector<int> body;
  body.reserve(n_);
  for (int i = 0; i < n_; ++i) {
    if (specs_[i].active) body.push_back(i);
  }
  std::vector<BroadBox> boxes(body.size());
  std::vector<char> movable(body.size());
  const double margin = 0.5 * skin_;
  for (size_t k = 0; k < body.size(); ++k) {
    const int i = body[k];
    const Vec2 c = position(i);
    if (rotates_[i]) {
      // A circle around the centroid holds the body at any angle: turning never makes the
      // list stale.
      const double r = circumradius_[i] + margin;
      boxes[k] = {c.x, c.y, r, r};
    } else {
      const Aabb& b = rotated_box_[i];
      boxes[k] = {c.x + 0.5 * (b.lo.x + b.hi.x), c.y + 0.5 * (b.lo.y + b.hi.y),
                  0.5 * b.width() + margin, 0.5 * b.height() + margin};
    }
    const BodySpec& s = specs_[i];
    movable[k] = s.kind == BodyKind::kFree || s.kind == BodyKind::kLoadControlled ||
                 (s.kind == BodyKind::kPrescribed && (norm(s.velocity) > 0.0 || s.angular_velocity != 0.0));
  }
  auto candidates = find_candidate_pairs(boxes, movable, options_.window);
  for (auto& [a, b] : candidates) {
    a = body[a];
    b = body[b];
  }
  // Two walls (no size of their own) have no contact stiffness in the model: they do not
  // interact (docs/model.md section 2 gives a wall the stiffness of the grain it touches).
  std::erase_if(candidates, [this](const std::pair<int, int>& c) {
    const BodySpec& a = specs_[c.first];
    const BodySpec& b = specs_[c.second];
    return !a.active || !b.active || (a.stiffness_size == 0.0 && b.stiffness_size == 0.0);
  });

  std::vector<ContactPair> next;
  next.reserve(candidates.size());
  size_t old = 0;
  for (const auto& [i, j] : candidates) {
    while (old < pairs_.size() && (pairs_[old].i < i || (pairs_[old].i == i && pairs_[old].j < j))) {
      ++old;
    }
    if (old < pairs_.size() && pairs_[old].i == i && pairs_[old].j == j) {
      next.push_back(pairs_[old]);  // keeps the history
      continue;
    }
    ContactPair p;
    p.i = i;
    p.j = j;
    p.parameters = pair_parameters(i, j);
    next.push_back(p);
  }
  // A live contact that left the list (it cannot, with a skin, unless bodies jumped): its
  // stored energy is accounted for, not lost.
  for (const ContactPair& p : pairs_) {
    if (!p.active) continue;
    const bool kept = std::binary_search(next.begin(), next.end(), p);
    if (!kept) ledger_.released_at_contact_end += p.stored_normal + p.stored_tangential;
  }
  pairs_ = std::move(next);
  note_pair_laws();
  q_at_build_ = q_;
  ++rebuilds_;
}

void World::note_pair_laws() {
  has_plastic_pairs_ = std::any_of(pairs_.begin(), pairs_.end(),
                                   [](const ContactPair& p) { return p.parameters.law == NormalLaw::kPlastic; });
  index_body_pairs();
}

void World::index_body_pairs() {
  // A counting sort of the pairs' moving ends by body; pairs are visited in order, so each
  // body's list is in pair order.
  body_pair_start_.assign(static_cast<size_t>(n_) + 1, 0);
  for (const ContactPair& p : pairs_) {
    if (!fixed_[p.i]) ++body_pair_start_[p.i + 1];
    if (!fixed_[p.j]) ++body_pair_start_[p.j + 1];
  }
  for (int b = 0; b < n_; ++b) body_pair_start_[b + 1] += body_pair_start_[b];
  body_pairs_.resize(static_cast<size_t>(body_pair_start_[n_]));
  std::vector<int> fill(body_pair_start_.begin(), body_pair_start_.end() - 1);
  for (size_t k = 0; k < pairs_.size(); ++k) {
    const int entry = 2 * static_cast<int>(k);
    if (!fixed_[pairs_[k].i]) body_pairs_[fill[pairs_[k].i]++] = entry;
    if (!fixed_[pairs_[k].j]) body_pairs_[fill[pairs_[k].j]++] = entry + 1;
  }
}

double World::step_motion(int i) const {
  const double vx = v_[i], vy = v_[n_ + i], w = v_[2 * n_ + i];
  return (std::sqrt(vx * vx + vy * vy) + std::abs(w) * circumradius_[i]) * time_step_.dt;
}

World::StaleCheck World::check_movers(size_t begin, size_t end) const {
  StaleCheck c;
  for (size_t m = begin; m < end; ++m) {
    const int i = movers_[m];
    // Tunnelling guard: a body that moves more than the skin in one step could pass a
    // contact between two list rebuilds.
    if (c.first_tunnelling == StaleCheck::kNone && step_motion(i) > skin_ && options_.stability.enabled) {
      c.first_tunnelling = m;
    }
    double dx = q_[i] - q_at_build_[i];
    if (options_.window.periodic()) dx = options_.window.minimum_image(dx);
    const double dy = q_[n_ + i] - q_at_build_[n_ + i];
    c.farthest2 = std::max(c.farthest2, dx * dx + dy * dy);
    if (!rotates_[i] && q_[2 * n_ + i] != q_at_build_[2 * n_ + i]) {
      c.first_turned = m;
      return c;
    }
  }
  return c;
}

bool World::pair_list_stale() {
  // Each chunk of movers on the thread of its share; then the chunks in order, so that the
  // answer is a serial loop's: the first mover that tunnels (a failure) or turned (stale)
  // decides, and only then the farthest move.
  stale_checks_.resize((movers_.size() + kBodiesPerChunk - 1) / kBodiesPerChunk);
  threads_->for_chunks(movers_.size(), kBodiesPerChunk, [this](size_t begin, size_t end) {
    stale_checks_[begin / kBodiesPerChunk] = check_movers(begin, end);
  });
  double farthest2 = 0.0;
  for (const StaleCheck& c : stale_checks_) {
    if (c.first_tunnelling != StaleCheck::kNone && c.first_tunnelling <= c.first_turned) {
      const int i = movers_[c.first_tunnelling];
      const double motion = step_motion(i);
      fail("tunnelling",
           "body " + std::to_string(i) + " ('" + specs_[i].name + "') moves " + format_number(motion) +
               " m in one step, more than the pair-list skin of " + format_number(skin_) + " m",
           time_step_.dt * skin_ / motion);
    }
    if (c.first_turned != StaleCheck::kNone) return true;
    farthest2 = std::max(farthest2, c.farthest2);
  }
  return farthest2 > 0.25 * skin_ * skin_;
}

}  // namespace kerf
