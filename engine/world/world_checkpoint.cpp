// A world's checkpoint, and its restoration into a world built from the same scene. The
// checkpoint may have come from another machine, a disk or a user: it is checked whole against
// this world (sizes, indices, flags, numbers) before anything is replaced, so that a wrong one
// is refused with the field that is wrong, and never indexes past an array.
#include <cmath>
#include <stdexcept>
#include <string>

#include "kerf/util/format.h"
#include "world/world.h"
#include "world/world_modules.h"

namespace kerf {

namespace {

[[noreturn]] void refuse(const std::string& what) { throw std::invalid_argument("checkpoint: " + what); }

std::string indexed(const char* field, size_t k) { return std::string(field) + "[" + std::to_string(k) + "]"; }

void check_size(const char* field, size_t size, size_t expected, const std::string& of_this_world) {
  if (size != expected) {
    refuse(std::string(field) + " has " + std::to_string(size) + " entries; " + of_this_world + " (" +
           std::to_string(expected) + "): it was taken from a world of another scene");
  }
}

void check_finite(const std::string& field, double x) {
  if (!std::isfinite(x)) refuse(field + " = " + format_number(x) + " is not finite");
}

void check_finite(const char* field, std::span<const double> values) {
  for (size_t k = 0; k < values.size(); ++k) check_finite(indexed(field, k), values[k]);
}

void check_non_negative(const std::string& field, double x) {
  if (!(std::isfinite(x) && x >= 0.0)) refuse(field + " = " + format_number(x) + " is out of range; allowed [0, inf)");
}

// Steps and rebuilds are counted on from the checkpoint's: far below 2^53, never near overflow.
void check_count(const char* field, long long x) {
  constexpr long long kLargest = 1ll << 53;
  if (x < 0 || x > kLargest) refuse(std::string(field) + " = " + std::to_string(x) + " is out of range; allowed [0, 2^53]");
}

// A pair's constants: numbers >= 0, each finite but the reduced mass of two bodies that never
// move (infinite); and laws this build knows.
void check_pair_parameters(const std::string& at, const PairParameters& p) {
  const std::pair<const char*, double> finite[] = {
      {"normal_stiffness", p.normal_stiffness},         {"tangential_stiffness", p.tangential_stiffness},
      {"normal_damping", p.normal_damping},             {"tangential_damping", p.tangential_damping},
      {"friction", p.friction},                         {"contact_length_sum", p.contact_length_sum},
      {"damping_ratio", p.damping_ratio},               {"damping_ratio_corner", p.damping_ratio_corner},
      {"damping_scale", p.damping_scale},               {"yield_force_per_chord", p.yield_force_per_chord},
      {"elastic_stiffness", p.elastic_stiffness},       {"elastic_damping", p.elastic_damping},
  };
  for (const auto& [name, x] : finite) check_non_negative(at + ".parameters." + name, x);
  if (!(p.effective_mass >= 0.0)) {
    refuse(at + ".parameters.effective_mass = " + format_number(p.effective_mass) +
           " is out of range; allowed [0, inf]");
  }
  const int law = static_cast<int>(p.law);
  if (law != static_cast<int>(NormalLaw::kArea) && law != static_cast<int>(NormalLaw::kPlastic)) {
    refuse(at + ".parameters.law = " + std::to_string(law) + " is not a normal law of this build (0 or 1)");
  }
  const int sizing = static_cast<int>(p.damping_sizing);
  if (sizing != static_cast<int>(DampingSizing::kContactStiffness) &&
      sizing != static_cast<int>(DampingSizing::kNormalStiffness)) {
    refuse(at + ".parameters.damping_sizing = " + std::to_string(sizing) +
           " is not a damping sizing of this build (0 or 1)");
  }
}

// The pair list as the world keeps it: bodies of this world, i < j, sorted, each pair once.
void check_pairs(const std::vector<ContactPair>& pairs, int bodies) {
  const std::string range = "; allowed [0, " + std::to_string(bodies - 1) + "] (the bodies of this world)";
  for (size_t k = 0; k < pairs.size(); ++k) {
    const ContactPair& p = pairs[k];
    const std::string at = indexed("pairs", k);
    if (p.i < 0 || p.i >= bodies) refuse(at + ".i = " + std::to_string(p.i) + " is out of range" + range);
    if (p.j < 0 || p.j >= bodies) refuse(at + ".j = " + std::to_string(p.j) + " is out of range" + range);
    if (!(p.i < p.j)) refuse(at + " = (" + std::to_string(p.i) + ", " + std::to_string(p.j) + "): i must be below j");
    if (k > 0 && !(pairs[k - 1] < p)) {
      refuse(at + " = (" + std::to_string(p.i) + ", " + std::to_string(p.j) + ") does not follow pairs[" +
             std::to_string(k - 1) + "] = (" + std::to_string(pairs[k - 1].i) + ", " + std::to_string(pairs[k - 1].j) +
             "): the list is sorted, each pair once");
    }
    check_pair_parameters(at, p.parameters);
    check_finite(at + ".history.tangential_displacement", p.history.tangential_displacement);
    check_finite(at + ".history.plastic_depth", p.history.plastic_depth);
    const std::pair<const char*, double> state[] = {
        {"stored_normal", p.stored_normal},
        {"stored_tangential", p.stored_tangential},
        {"last_elastic_power", p.last_elastic_power},
        {"last_area", p.last_area},
        {"last_point.x", p.last_point.x},
        {"last_point.y", p.last_point.y},
        {"last_normal.x", p.last_normal.x},
        {"last_normal.y", p.last_normal.y},
        {"last_normal_force", p.last_normal_force},
        {"last_normal_elastic", p.last_normal_elastic},
        {"last_tangential_force", p.last_tangential_force},
    };
    for (const auto& [name, x] : state) check_finite(at + "." + name, x);
  }
}

void check_ledger(const EnergyLedger& e) {
  const std::pair<const char*, double> terms[] = {
      {"work_prescribed", e.work_prescribed},
      {"work_loads", e.work_loads},
      {"work_fluid", e.work_fluid},
      {"damping_normal", e.damping_normal},
      {"damping_tangential", e.damping_tangential},
      {"friction", e.friction},
      {"plastic", e.plastic},
      {"released_at_contact_end", e.released_at_contact_end},
      {"throughput", e.throughput},
      {"work_in_magnitude", e.work_in_magnitude},
      {"initial", e.initial},
      {"kinetic", e.kinetic},
      {"stored_normal", e.stored_normal},
      {"stored_tangential", e.stored_tangential},
  };
  for (const auto& [name, x] : terms) check_finite(std::string("ledger.") + name, x);
}

}  // namespace

WorldCheckpoint World::checkpoint() const {
  WorldCheckpoint c;
  c.time = time_;
  c.steps = steps_;
  c.q = q_;
  c.v = v_;
  c.a = a_;
  c.integrator_state = integrator_->internal_state();
  c.pairs = pairs_;
  c.q_at_build = q_at_build_;
  c.rebuilds = rebuilds_;
  c.ledger = ledger_;
  c.max_error = max_error_;
  c.max_overlap_fraction = max_overlap_fraction_;
  for (const BodySpec& b : specs_) {
    c.fixed_shapes.push_back(b.shape);
    c.active.push_back(b.active);
  }
  for (const auto& o : modules_->observers) c.observer_states.push_back(o->save_state());
  return c;
}

void World::check_checkpoint(const WorldCheckpoint& c) const {
  const std::string bodies = std::to_string(n_) + " bodies";
  const std::string dofs = "this world has 3 degrees of freedom for each of its " + bodies;
  check_non_negative("time", c.time);
  check_count("steps", c.steps);
  check_count("rebuilds", c.rebuilds);
  check_size("q", c.q.size(), q_.size(), dofs);
  check_size("v", c.v.size(), v_.size(), dofs);
  check_size("a", c.a.size(), a_.size(), dofs);
  check_size("q_at_build", c.q_at_build.size(), q_.size(), dofs);
  check_finite("q", c.q);
  check_finite("v", c.v);
  check_finite("a", c.a);
  check_finite("q_at_build", c.q_at_build);
  integrator_->check_internal_state(c.integrator_state);
  check_pairs(c.pairs, n_);
  check_ledger(c.ledger);
  check_non_negative("max_error.max_position_correction", c.max_error.max_position_correction);
  check_non_negative("max_error.max_velocity_correction", c.max_error.max_velocity_correction);
  check_non_negative("max_overlap_fraction", c.max_overlap_fraction);
  check_size("fixed_shapes", c.fixed_shapes.size(), specs_.size(), "this world has a shape for each of its " + bodies);
  check_size("active", c.active.size(), specs_.size(), "this world has a flag for each of its " + bodies);
  for (int i = 0; i < n_; ++i) {
    const std::string at = indexed("active", static_cast<size_t>(i));
    if (c.active[i] != 0 && c.active[i] != 1) refuse(at + " = " + std::to_string(int{c.active[i]}) + " is not 0 or 1");
    if (specs_[i].kind != BodyKind::kFixed && c.active[i] != 1) {
      refuse(at + " = 0, but body " + std::to_string(i) + " ('" + specs_[i].name + "') is not fixed: only a fixed body may be inactive");
    }
    if (specs_[i].kind != BodyKind::kFixed) continue;
    const std::string defect = convex_polygon_defect(c.fixed_shapes[i].vertices());
    if (!defect.empty()) refuse(indexed("fixed_shapes", static_cast<size_t>(i)) + " " + defect);
  }
  check_size("observer_states", c.observer_states.size(), modules_->observers.size(),
             "this world has a state for each of its " + std::to_string(modules_->observers.size()) + " observers");
  for (size_t k = 0; k < modules_->observers.size(); ++k) modules_->observers[k]->check_state(c.observer_states[k], *this);
}

void World::restore(const WorldCheckpoint& c) {
  check_checkpoint(c);
  for (int i = 0; i < n_; ++i) {
    specs_[i].active = c.active[i];
    if (specs_[i].kind == BodyKind::kFixed) reshape_fixed_body(i, c.fixed_shapes[i]);
  }
  time_ = c.time;
  steps_ = c.steps;
  q_ = c.q;
  v_ = c.v;
  a_ = c.a;
  integrator_->restore_internal_state(c.integrator_state);
  pairs_ = c.pairs;
  note_pair_laws();
  q_at_build_ = c.q_at_build;
  rebuilds_ = c.rebuilds;
  ledger_ = c.ledger;
  max_error_ = c.max_error;
  max_overlap_fraction_ = c.max_overlap_fraction;
  for (size_t k = 0; k < modules_->observers.size(); ++k) {
    modules_->observers[k]->restore_state(c.observer_states[k], *this);
  }
  // The turned shapes follow from the angles.
  for (int i = 0; i < n_; ++i) turn_shape(i);
}

}  // namespace kerf
