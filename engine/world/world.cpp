#include "world/world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "world/broad_phase.h"
#include "world/load_control.h"
#include "world/world_modules.h"
#include "world/step_threads.h"
#include "world/time_step.h"
#include "util/fnv1a.h"
#include "kerf/util/format.h"

namespace kerf {

namespace {

[[noreturn]] void bad_body(const BodySpec& b, int index, const std::string& what) {
  throw std::invalid_argument("body " + std::to_string(index) + " ('" + b.name + "'): " + what);
}

void validate_body(const BodySpec& b, int index) {
  const std::string defect = convex_polygon_defect(b.shape.vertices());
  if (!defect.empty()) bad_body(b, index, "shape " + defect);
  if (b.material == nullptr) bad_body(b, index, "material is missing");
  validate_material(*b.material);
  if (!(std::isfinite(b.depth) && b.depth > 0.0)) {
    bad_body(b, index, "depth = " + format_number(b.depth) + " m is out of range; allowed (0, inf)");
  }
  if (!(std::isfinite(b.stiffness_size) && b.stiffness_size >= 0.0)) {
    bad_body(b, index, "stiffness_size = " + format_number(b.stiffness_size) + " m is out of range; allowed [0, inf)");
  }
  if (b.kind == BodyKind::kFree && b.stiffness_size == 0.0) {
    bad_body(b, index, "stiffness_size = 0 is allowed only for walls; a free body needs its size");
  }
  if (!(std::isfinite(b.contact_length) && b.contact_length >= 0.0)) {
    bad_body(b, index, "contact_length = " + format_number(b.contact_length) + " m is out of range; allowed [0, inf)");
  }
  if (!is_finite(b.velocity) || !std::isfinite(b.angular_velocity)) {
    bad_body(b, index, "velocity and angular_velocity must be finite");
  }
  if (!b.active && b.kind != BodyKind::kFixed) bad_body(b, index, "only a fixed body may be inactive");
  if (b.kind == BodyKind::kLoadControlled &&
      !(std::isfinite(b.load) && std::isfinite(b.load_mass) && b.load_mass >= 0.0)) {
    bad_body(b, index, "load and load_mass must be finite, load_mass >= 0");
  }
}

}  // namespace

World::World(std::vector<BodySpec> bodies, WorldOptions options,
             std::vector<std::unique_ptr<ForceModule>> modules,
             std::vector<std::unique_ptr<StepObserver>> observers)
    : n_(static_cast<int>(bodies.size())),
      specs_(std::move(bodies)),
      options_(options),
      contact_model_(make_contact_model(options_.contact)) {
  if (options_.window.periodic() && !std::isfinite(options_.window.length)) {
    throw std::invalid_argument("window.length must be finite");
  }
  if (!(options_.steps_per_collision >= 4)) {
    throw std::invalid_argument("steps_per_collision = " + std::to_string(options_.steps_per_collision) +
                                " is out of range; allowed [4, inf)");
  }
  if (!(std::isfinite(options_.time_step) && options_.time_step >= 0.0)) {
    throw std::invalid_argument("time_step = " + format_number(options_.time_step) + " s is out of range; allowed [0, inf) (0: automatic)");
  }
  if (!(options_.threads >= 0 && options_.threads <= 1024)) {
    throw std::invalid_argument("threads = " + std::to_string(options_.threads) +
                                " is out of range; allowed [0, 1024] (0: every core)");
  }
  for (int i = 0; i < n_; ++i) validate_body(specs_[i], i);
  threads_ = std::make_unique<StepThreads>(resolve_thread_count(options_.threads));

  const size_t dofs = 3 * static_cast<size_t>(n_);
  q_.assign(dofs, 0.0);
  v_.assign(dofs, 0.0);
  a_.assign(dofs, 0.0);
  force_.assign(dofs, 0.0);
  patch_chord_.assign(static_cast<size_t>(n_), 0.0);
  inverse_mass_.assign(dofs, 0.0);
  mass_.resize(n_);
  inertia_.resize(n_);
  area_.resize(n_);
  circumradius_.resize(n_);
  contact_length_.resize(n_);
  local_shape_.resize(n_);
  rotates_.resize(n_);
  fixed_.resize(n_);
  smallest_free_size_ = INFINITY;
  double fastest = 0.0;
  bool any_load = false;
  for (int i = 0; i < n_; ++i) {
    const BodySpec& b = specs_[i];
    fixed_[i] = b.kind == BodyKind::kFixed;
    const PolygonProperties p = polygon_properties(b.shape.vertices());
    local_shape_[i] = b.shape.translated(-p.centroid);
    area_[i] = p.area;
    mass_[i] = b.material->density * p.area * b.depth;
    inertia_[i] = b.material->density * b.depth * p.polar_moment;
    double r = 0.0;
    for (Vec2 v : local_shape_[i]) r = std::max(r, norm(v));
    circumradius_[i] = r;
    contact_length_[i] = b.contact_length > 0.0 ? b.contact_length : p.mean_vertex_distance;
    q_[i] = p.centroid.x;
    q_[n_ + i] = p.centroid.y;
    q_[2 * n_ + i] = 0.0;
    if (options_.window.periodic()) q_[i] = options_.window.wrap(q_[i]);
    if (b.kind != BodyKind::kFixed) {
      v_[i] = b.velocity.x;
      v_[n_ + i] = b.velocity.y;
      v_[2 * n_ + i] = b.angular_velocity;
    }
    switch (b.kind) {
      case BodyKind::kFree:
        inverse_mass_[i] = inverse_mass_[n_ + i] = 1.0 / mass_[i];
        inverse_mass_[2 * n_ + i] = 1.0 / inertia_[i];
        smallest_free_size_ = std::min(smallest_free_size_, r);
        rotates_[i] = 1;
        break;
      case BodyKind::kLoadControlled: {
        any_load = true;
        const double m = b.load_mass > 0.0 ? b.load_mass : mass_[i];
        inverse_mass_[static_cast<int>(b.load_axis) * n_ + i] = 1.0 / m;
        rotates_[i] = b.angular_velocity != 0.0;
        break;
      }
      case BodyKind::kPrescribed:
        rotates_[i] = b.angular_velocity != 0.0;
        break;
      case BodyKind::kFixed:
        rotates_[i] = 0;
        break;
    }
    fastest = std::max(fastest, norm(b.velocity) + std::abs(b.angular_velocity) * r);
  }
  if (!std::isfinite(smallest_free_size_)) smallest_free_size_ = 0.0;
  // The per-step loops run over these lists, not over every body: a wire-saw scene is mostly
  // fixed surface pieces and spare slots, which never move, turn or feel a drive.
  for (int i = 0; i < n_; ++i) {
    if (specs_[i].kind != BodyKind::kFixed) movers_.push_back(i);
    if (rotates_[i]) rotating_.push_back(i);
    if (specs_[i].kind == BodyKind::kPrescribed || specs_[i].kind == BodyKind::kLoadControlled) driven_.push_back(i);
  }
  speed_scale_ = fastest > 0.0 ? fastest : 1.0;
  if (options_.window.periodic()) {
    // A wall along the window meets each grain through its nearest image only: it must reach
    // past both ends of the window by a grain's diameter, or a grain at the seam falls off it.
    double largest_free = 0.0;
    for (int i = 0; i < n_; ++i) {
      if (specs_[i].kind == BodyKind::kFree) largest_free = std::max(largest_free, 2.0 * circumradius_[i]);
    }
    for (int i = 0; i < n_; ++i) {
      const Aabb box = bounding_box(local_shape_[i].vertices());
      const double needed = options_.window.length + 2.0 * largest_free;
      if (specs_[i].kind != BodyKind::kFree && box.width() > 0.5 * options_.window.length && box.width() < needed) {
        bad_body(specs_[i], i, "spans " + format_number(box.width()) + " m of a periodic window of " +
                                   format_number(options_.window.length) + " m; a wall along the window must span at least " +
                                   format_number(needed) + " m (the window plus a grain at each end)");
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (specs_[i].kind == BodyKind::kFree && 2.0 * circumradius_[i] >= 0.5 * options_.window.length) {
        bad_body(specs_[i], i, "is " + format_number(2.0 * circumradius_[i]) + " m across; the periodic window of " +
                                   format_number(options_.window.length) + " m must be more than twice that");
      }
    }
  }

  modules_ = std::make_unique<Modules>();
  if (any_load) modules_->load_control = std::make_unique<LoadControl>(specs_, n_);
  modules_->physics = std::move(modules);
  modules_->observers = std::move(observers);

  skin_ = options_.skin > 0.0 ? options_.skin : 0.1 * (smallest_free_size_ > 0.0 ? smallest_free_size_ : 1.0);
  time_step_ = choose_time_step(*this, options_.time_step, options_.steps_per_collision);

  rotated_shape_ = local_shape_;
  rotated_box_.resize(n_);
  update_rotated_shapes();
  integrator_ = make_integrator(options_.integrator, dofs);
  {
    // Fixed bodies never move: the integrator steps the movers only (integrate/dof_ranges.h).
    std::vector<std::uint8_t> moving(dofs, 0);
    for (int i : movers_) moving[i] = moving[n_ + i] = moving[2 * n_ + i] = 1;
    moving_dofs_ = ranges_of(moving);
    integrator_->restrict_to(moving_dofs_);
  }
  integrator_->run_parts_with([this](const DofRanges& ranges, const Integrator::Part& part) {
    return over_mover_parts(ranges, part);
  });
  rebuild_pair_list();
  priming_ = true;
  compute_forces();
  priming_ = false;
  integrator_->prime(q_, v_, a_);
  ledger_ = EnergyLedger{};
  ledger_.initial = energy().kinetic + energy().stored_normal + energy().stored_tangential;
}

World::~World() = default;

ConvexPolygon World::polygon(int i) const {
  return rotated_shape_[i].translated(position(i));
}

void World::turn_shape(int i) {
  rotated_box_[i] = rotated_shape_[i].assign_rotated(local_shape_[i], Rotation::from_angle(q_[2 * n_ + i]));
}

double World::over_mover_parts(const DofRanges& ranges, const Integrator::Part& part) {
  // Thread k steps the x, y and phi of the movers of its share: the bodies it settles and
  // gathers the forces of (step_threads.h), so that their lines stay in its cache. The movers
  // of a chunk are one interval of bodies (movers_ is increasing); its dofs are that interval
  // in each of the three blocks of q, cut by the ranges. One thread takes each range whole.
  if (threads_->threads() == 1) {
    double largest = 0.0;
    for (const DofRange& r : ranges) largest = std::max(largest, part(r.begin, r.end));
    return largest;
  }
  const size_t n = static_cast<size_t>(n_);
  part_maxima_.assign((movers_.size() + kBodiesPerChunk - 1) / kBodiesPerChunk, 0.0);
  threads_->for_chunks(movers_.size(), kBodiesPerChunk, [&](size_t begin, size_t end) {
    const size_t first = static_cast<size_t>(movers_[begin]), last = static_cast<size_t>(movers_[end - 1]) + 1;
    double largest = 0.0;
    for (size_t block = 0; block < 3; ++block) {
      for (const DofRange& r : ranges) {
        const size_t lo = std::max(r.begin, block * n + first), hi = std::min(r.end, block * n + last);
        if (lo < hi) largest = std::max(largest, part(lo, hi));
      }
    }
    part_maxima_[begin / kBodiesPerChunk] = largest;
  });
  double largest = 0.0;
  for (double m : part_maxima_) largest = std::max(largest, m);
  return largest;
}

void World::update_rotated_shapes() {
  if (steps_ > 0) {
    // Shapes that cannot turn stay as they are; each one that can is its own (any thread).
    threads_->for_chunks(rotating_.size(), kBodiesPerChunk, [this](size_t begin, size_t end) {
      for (size_t k = begin; k < end; ++k) turn_shape(rotating_[k]);
    });
    return;
  }
  for (int i = 0; i < n_; ++i) {
    if (rotates_[i] || specs_[i].active) turn_shape(i);
  }
}

namespace {

// Adds the time since the last mark to `sink`, when profiling.
class PhaseClock {
 public:
  explicit PhaseClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void mark(double& sink) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    sink += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace

void World::step() {
  const double dt = time_step_.dt;
  PhaseClock clock(options_.profile);
  if (modules_->load_control) modules_->load_control->begin_step(q_);
  integrator_->predict(dt, q_, v_);
  update_rotated_shapes();
  clock.mark(profile_.integrate);
  if (pair_list_stale()) rebuild_pair_list();
  clock.mark(profile_.pair_list);
  // compute_forces times its own parts; what is left of it is load control and the guard.
  const double inside_before = profile_inside_forces();
  double forces = 0.0;
  compute_forces();
  clock.mark(forces);
  profile_.other_forces += forces - (profile_inside_forces() - inside_before);
  integrator_->correct(dt, a_, q_, v_);
  // Before the wrap: the load's path is the unwrapped one.
  if (modules_->load_control) modules_->load_control->tally_work(q_, ledger_);
  if (options_.window.periodic()) {
    threads_->for_chunks(movers_.size(), kBodiesPerChunk, [this](size_t begin, size_t end) {
      for (size_t m = begin; m < end; ++m) q_[movers_[m]] = options_.window.wrap(q_[movers_[m]]);
    });
  }
  time_ += dt;
  ++steps_;
  clock.mark(profile_.integrate);

  const StepErrorEstimate e = last_step_error();
  max_error_.max_position_correction = std::max(max_error_.max_position_correction, e.max_position_correction);
  max_error_.max_velocity_correction = std::max(max_error_.max_velocity_correction, e.max_velocity_correction);
  if (options_.stability.enabled && options_.stability.energy_check_interval > 0 &&
      steps_ % options_.stability.energy_check_interval == 0) {
    check_energy_growth();
  }
  clock.mark(profile_.other_forces);
  for (size_t k = 0; k < modules_->observers.size(); ++k) {
    modules_->observers[k]->after_step(*this);
    if (options_.profile) {
      if (profile_.observers.size() <= k) profile_.observers.emplace_back(std::string(modules_->observers[k]->name()), 0.0);
      clock.mark(profile_.observers[k].second);
    }
  }
}

double World::profile_inside_forces() const {
  double t = profile_.contacts;
  for (const auto& m : profile_.modules) t += m.second;
  return t;
}

void World::require_fixed(int i, const char* what) const {
  if (i < 0 || i >= n_ || specs_[i].kind != BodyKind::kFixed) {
    throw std::invalid_argument(std::string(what) + ": body " + std::to_string(i) + " is not a fixed body");
  }
}

void World::reshape_fixed_body(int i, const ConvexPolygon& world_shape) {
  require_fixed(i, "reshape_fixed_body");
  const PolygonProperties p = polygon_properties(world_shape.vertices());
  specs_[i].shape = world_shape;
  local_shape_[i] = world_shape.translated(-p.centroid);
  rotated_shape_[i] = local_shape_[i];
  rotated_box_[i] = bounding_box(local_shape_[i].vertices());
  area_[i] = p.area;
  double r = 0.0;
  for (Vec2 v : local_shape_[i]) r = std::max(r, norm(v));
  circumradius_[i] = r;
  if (specs_[i].contact_length <= 0.0) contact_length_[i] = p.mean_vertex_distance;
  q_[i] = options_.window.periodic() ? options_.window.wrap(p.centroid.x) : p.centroid.x;
  q_[n_ + i] = p.centroid.y;
  q_[2 * n_ + i] = 0.0;
  // A reshaped piece is new material: its contacts begin anew (a plastic indentation and a
  // tangential spring belong to the shape that is gone).
  for (ContactPair& c : pairs_) {
    if (c.active && (c.i == i || c.j == i)) end_contact(c);
  }
}

void World::set_fixed_body_active(int i, bool on) {
  require_fixed(i, "set_fixed_body_active");
  specs_[i].active = on;
}

void World::advance_to(double t_end) {
  while (time_ < t_end) step();
}

void World::compute_forces() {
  // Only the bodies that move have forces (fixed ones are not summed and stay 0: clearing the
  // surface's ~1300 slots every step was 6 % of the reference scene's step). The contacts
  // set them first (gather_contact_forces: each mover's sum from 0), the rest add.
  PhaseClock clock(options_.profile && !priming_);
  if (options_.window.periodic()) {
    compute_contact_forces<true>();
  } else {
    compute_contact_forces<false>();
  }
  clock.mark(profile_.contacts);
  if (modules_->load_control) modules_->load_control->add_forces(force_);
  if (!modules_->physics.empty()) {
    const ModuleContext context{n_, q_, v_, &specs_, &rotated_box_, time_};
    for (size_t k = 0; k < modules_->physics.size(); ++k) {
      const auto& module = modules_->physics[k];
      const double work = module->add_forces(context, force_, priming_ ? 0.0 : time_step_.dt);
      if (options_.profile && !priming_) {
        if (profile_.modules.size() <= k) profile_.modules.emplace_back(std::string(module->name()), 0.0);
        clock.mark(profile_.modules[k].second);
      }
      ledger_.work_fluid += work;
      ledger_.throughput += std::abs(work);
      ledger_.work_in_magnitude += std::abs(work);
    }
  }
  tally_prescribed_work();
  // Accelerations, and the guard against non-finite values: one sum per part, checked once
  // (each mover's on the thread of its share). Fixed bodies keep a = 0 (they never move; what
  // the contacts push on them is not theirs).
  const auto accelerations = [this](size_t begin, size_t end) {
    double sum = 0.0;
    for (size_t k = begin; k < end; ++k) {
      a_[k] = force_[k] * inverse_mass_[k];
      sum += a_[k];
    }
    return std::isfinite(sum) ? 0.0 : 1.0;
  };
  if (over_mover_parts(moving_dofs_, accelerations) > 0.0 && options_.stability.enabled) {
    for (size_t k = 0; k < a_.size(); ++k) {
      if (std::isfinite(a_[k]) && std::isfinite(q_[k]) && std::isfinite(v_[k])) continue;
      const int body = static_cast<int>(k % n_);
      const char* dof = k < static_cast<size_t>(n_) ? "x" : k < 2 * static_cast<size_t>(n_) ? "y" : "phi";
      fail("non-finite state", "body " + std::to_string(body) + " ('" + specs_[body].name +
                                   "'): " + dof + " acceleration, position or velocity is not finite",
           suggested_dt());
    }
  }
}

void World::tally_prescribed_work() {
  // A prescribed degree of freedom is held at its velocity by a drive that balances the
  // forces on it: the drive does work -F v per unit time on the system.
  const double dt = time_step_.dt;
  double work = 0.0;
  for (int i : driven_) {
    for (int d = 0; d < 3; ++d) {
      const size_t k = static_cast<size_t>(d) * n_ + i;
      if (inverse_mass_[k] == 0.0) work -= force_[k] * v_[k] * dt;
    }
  }
  ledger_.work_prescribed += work;
  ledger_.throughput += std::abs(work);
  ledger_.work_in_magnitude += std::abs(work);
}

StepErrorEstimate World::last_step_error() const {
  const StepErrorEstimate raw = integrator_->last_error();
  const double length = smallest_free_size_ > 0.0 ? smallest_free_size_ : 1.0;
  return {raw.max_position_correction / length, raw.max_velocity_correction / speed_scale_};
}

EnergyLedger World::energy() const {
  EnergyLedger e = ledger_;
  double kinetic = 0.0;
  for (size_t k = 0; k < v_.size(); ++k) {
    if (inverse_mass_[k] > 0.0) kinetic += 0.5 * v_[k] * v_[k] / inverse_mass_[k];
  }
  e.kinetic = kinetic;
  e.stored_normal = 0.0;
  e.stored_tangential = 0.0;
  for (const ContactPair& p : pairs_) {
    if (!p.active) continue;
    e.stored_normal += p.stored_normal;
    e.stored_tangential += p.stored_tangential;
  }
  return e;
}

void World::check_energy_growth() {
  // Energy may not grow beyond what entered: the initial energy plus every joule that work
  // brought in (counted in magnitude, so that a load doing work back and forth still counts).
  const EnergyLedger e = energy();
  const double now = e.kinetic + e.stored_normal + e.stored_tangential;
  const double entered = std::max(e.initial + e.work_in_magnitude, 1e-300);
  if (now > options_.stability.max_energy_growth * entered) {
    // Name the body that carries the most kinetic energy: where the growth shows.
    int hottest = 0;
    double hottest_energy = -1.0;
    for (int i = 0; i < n_; ++i) {
      double k = 0.0;
      for (int d = 0; d < 3; ++d) {
        const size_t dof = static_cast<size_t>(d) * n_ + i;
        if (inverse_mass_[dof] > 0.0) k += 0.5 * v_[dof] * v_[dof] / inverse_mass_[dof];
      }
      if (k > hottest_energy) {
        hottest_energy = k;
        hottest = i;
      }
    }
    fail("energy growth",
         "kinetic + stored energy " + format_number(now) + " J exceeds " +
             format_number(options_.stability.max_energy_growth) + " x the energy that entered (" +
             format_number(entered) + " J), most of it in body " + std::to_string(hottest) + " ('" +
             specs_[hottest].name + "'): the integration is unstable",
         suggested_dt());
  }
}

double World::suggested_dt() const {
  // The automatic choice if the step in use is longer, else half the step in use.
  const double automatic = time_step_.contact_time / options_.steps_per_collision;
  return automatic > 0.0 && automatic < time_step_.dt ? automatic : 0.5 * time_step_.dt;
}

double World::pair_stable_dt(int i, int j) const {
  return pair_timing(*this, i, j).contact_time / options_.steps_per_collision;
}

void World::fail(const std::string& quantity, const std::string& message, double stable_dt) const {
  std::ostringstream s;
  s.precision(6);
  s << "unstable at t = " << time_ << " s (step " << steps_ << ", dt = " << time_step_.dt
    << " s): " << message;
  if (steps_ == 0) {
    s << "; at t = 0 this comes from the input, not the time step: fix the initial state";
  } else {
    s << "; a stable time step would be about " << stable_dt << " s";
  }
  throw SimulationError(quantity, s.str(), time_, steps_, time_step_.dt, stable_dt);
}

uint64_t World::state_digest() const {
  Fnv1a h;
  h.value(time_).value(steps_);
  h.bytes(q_.data(), q_.size() * sizeof(double));
  h.bytes(v_.data(), v_.size() * sizeof(double));
  // A run stopped by the guard ends between predict and correct, where the integrator has no
  // consistent internal state to give: the digest is then of q, v and the contacts only.
  try {
    const std::vector<double> internal = integrator_->internal_state();
    h.bytes(internal.data(), internal.size() * sizeof(double));
  } catch (const std::logic_error&) {
    h.value(steps_);
  }
  for (const ContactPair& p : pairs_) {
    if (!p.active) continue;  // inactive entries depend on when the list was built
    h.value(p.i).value(p.j).value(p.history.tangential_displacement).value(p.stored_normal);
  }
  return h.digest();
}

}  // namespace kerf
