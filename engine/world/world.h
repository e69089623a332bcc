// The world: rigid polygonal bodies, their contacts, and the step loop.
//
// State lives in flat arrays (q, v, a: the x of every body, then every y, then every phi), so
// that the integrator and the force loop run over contiguous memory. The step loop is
// assembled from what the scene uses: the periodic minimum image, load control, the slurry
// and fracture are separate pieces, and a scene without one allocates none of its state and
// runs none of its code.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "contact/contact_law.h"
#include "contact/pair_parameters.h"
#include "integrate/integrator.h"
#include "world/body.h"
#include "world/contact_pair.h"
#include "world/energy_ledger.h"
#include "world/force_module.h"
#include "world/periodic_window.h"
#include "world/stability.h"

namespace kerf {

class StepThreads;

struct WorldOptions {
  PeriodicWindow window;  // length 0: not periodic
  ContactRules contact;
  // The default follows the work-precision report (kerf-sim accuracy, docs/engine.md): contact onset
  // makes both schemes first order, and Verlet is the cheaper step.
  IntegratorKind integrator = IntegratorKind::kVelocityVerlet;
  double time_step = 0.0;        // s; 0: chosen from the stiffest pair (see time_step.h)
  int steps_per_collision = 50;  // automatic dt = t_c / this
  // Verlet-list skin, m: pairs closer than this are kept in the list. 0: a tenth of the
  // smallest free body's circumradius.
  double skin = 0.0;
  StabilityLimits stability;
  // Time each part of the step (a few clock reads per step: for benchmarks, not for runs).
  bool profile = false;
  // Threads of the step (0: every core of the machine). The pairs' overlaps and forces and the
  // bodies' rotations are shared out; every sum is taken on one thread in a fixed order, so
  // that a run is the same to the bit for any count (tested), and the count is not physics.
  int threads = 1;
};

// Where the time of the steps went, in seconds, when WorldOptions::profile is on.
struct StepProfile {
  double integrate = 0.0;   // predict and correct
  double pair_list = 0.0;   // staleness check and rebuilds
  double contacts = 0.0;    // overlaps and contact forces
  double other_forces = 0.0;  // load control and the guard's checks
  std::vector<std::pair<std::string, double>> modules;    // each force module, by name
  std::vector<std::pair<std::string, double>> observers;  // each observer (fracture), by name
};

// The time step in use and why it was chosen (it is part of every run's output).
struct TimeStepChoice {
  double dt = 0.0;
  double contact_time = 0.0;  // t_c of the stiffest pair, s (0 if there is none)
  std::string reason;
};

// A live contact, for tests and snapshots.
struct ContactReport {
  int i = 0, j = 0;
  double area = 0.0;
  Vec2 point;  // world frame
  Vec2 normal;
  double normal_force = 0.0;
  double tangential_force = 0.0;
  bool sliding = false;
};

// Everything a run needs to go on exactly as if it had not stopped (not the scene itself: a
// checkpoint is restored into a world built from the same scene).
struct WorldCheckpoint {
  double time = 0.0;
  long long steps = 0;
  std::vector<double> q, v, a;
  std::vector<double> integrator_state;
  std::vector<ContactPair> pairs;
  std::vector<double> q_at_build;
  long long rebuilds = 0;
  EnergyLedger ledger;
  StepErrorEstimate max_error;
  double max_overlap_fraction = 0.0;
  std::vector<ConvexPolygon> fixed_shapes;  // every body's shape (only fixed ones change)
  std::vector<char> active;
  std::vector<std::vector<double>> observer_states;
};

// How the pairs of the contact list were settled, summed over every force evaluation since
// the world was made: what the overlap kernel's speeds (kerf-bench's BM_*Pair) come to in a run.
// A pair that stays apart is settled by its remembered face; the kernel's cold path runs for a
// pair first met with overlapping boxes, and again when the face that separates it changes.
struct PairOutcomes {
  long long boxes_apart = 0;       // the boxes do not overlap
  long long remembered_apart = 0;  // the remembered separating face still holds
  long long found_apart = 0;       // apart or touching, found by the kernel's cold path
  long long overlapping = 0;       // a contact

  // Of the pairs found apart with their boxes overlapping, the share the cold path settled.
  double cold_share_of_apart() const {
    const long long apart = found_apart + remembered_apart;
    return apart > 0 ? static_cast<double>(found_apart) / static_cast<double>(apart) : 0.0;
  }
};

struct PairListStats {
  long long rebuilds = 0;
  size_t pairs = 0;
};

class World {
 public:
  // Validates the bodies and options; throws std::invalid_argument naming the body or field.
  // `modules` are the physics modules the scene uses (the slurry, ...), in the order they run.
  World(std::vector<BodySpec> bodies, WorldOptions options,
        std::vector<std::unique_ptr<ForceModule>> modules = {},
        std::vector<std::unique_ptr<StepObserver>> observers = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  void step();
  // Steps until time() >= t_end.
  void advance_to(double t_end);

  double time() const { return time_; }
  long long steps() const { return steps_; }
  double dt() const { return time_step_.dt; }
  const TimeStepChoice& time_step_choice() const { return time_step_; }
  const WorldOptions& options() const { return options_; }

  int body_count() const { return n_; }
  const BodySpec& spec(int i) const { return specs_[i]; }
  Vec2 position(int i) const { return {q_[i], q_[n_ + i]}; }
  double angle(int i) const { return q_[2 * n_ + i]; }
  Vec2 velocity(int i) const { return {v_[i], v_[n_ + i]}; }
  double angular_velocity(int i) const { return v_[2 * n_ + i]; }
  double mass(int i) const { return mass_[i]; }
  double moment_of_inertia(int i) const { return inertia_[i]; }
  double area(int i) const { return area_[i]; }
  double circumradius(int i) const { return circumradius_[i]; }  // about the centroid
  double contact_length(int i) const { return contact_length_[i]; }  // a_i
  // The mass that resists a contact on body i: infinite for what a drive holds in place.
  double contact_mass(int i) const;
  // The constants of the contact law between bodies i and j (the pair rules of the options).
  PairParameters pair_parameters(int i, int j) const;
  // The body's vertices in the world frame now.
  ConvexPolygon polygon(int i) const;

  // Kinetic and stored energy now, with everything accumulated since t = 0.
  EnergyLedger energy() const;
  // The integrator's own error estimate: the largest correction of the last step, and the
  // largest over the run, as fractions of the smallest free body's size (positions) and of
  // the largest speed in the scene (velocities).
  StepErrorEstimate last_step_error() const;
  StepErrorEstimate max_step_error() const { return max_error_; }
  const StepProfile& profile() const { return profile_; }

  std::vector<ContactReport> contacts() const;
  // Calls f(i, j, normal_force, normal_elastic, point, normal) for every live contact (the
  // force with and without its damping; point and normal in the world frame, the normal from
  // i to j), without allocating.
  template <class F>
  void for_each_contact(F&& f) const {
    for (const ContactPair& p : pairs_) {
      if (p.active) {
        f(p.i, p.j, p.last_normal_force, p.last_normal_elastic, position(p.i) + p.last_point, p.last_normal);
      }
    }
  }

  // Fixed bodies may change shape, or be switched on and off, between steps (fracture cutting
  // the surface). Call rebuild_pair_list() after a batch of changes.
  void reshape_fixed_body(int i, const ConvexPolygon& world_shape);
  void set_fixed_body_active(int i, bool active);
  bool active(int i) const { return specs_[i].active; }
  // The largest overlap seen so far, as a fraction of the smaller body's area.
  double max_overlap_fraction() const { return max_overlap_fraction_; }
  PairListStats pair_list_stats() const { return {rebuilds_, pairs_.size()}; }
  const PairOutcomes& pair_outcomes() const { return pair_outcomes_; }
  // Rebuilds the pair list now (results do not depend on when it is rebuilt: tested).
  void rebuild_pair_list();

  // A checkpoint of the state after the last step, and its restoration into a world built
  // from the same scene; the resumed run is bit-identical to the uninterrupted one (tested).
  // A checkpoint may come from anywhere (another machine, a disk, a user): restore checks it
  // whole against this world first (every size, index, flag and number), and throws
  // std::invalid_argument naming the field, its value and what is allowed, leaving the world
  // as it was (world_checkpoint.cpp).
  WorldCheckpoint checkpoint() const;
  void restore(const WorldCheckpoint& c);

  // A 64-bit hash (FNV-1a) of the full state: time, q, v, the integrator's internal state
  // and every contact history. Equal digests mean bit-identical states.
  uint64_t state_digest() const;

 private:
  struct Modules;  // the optional parts of the step loop
  void require_fixed(int i, const char* what) const;
  void check_checkpoint(const WorldCheckpoint& c) const;  // restore's checks; throws
  double profile_inside_forces() const;

  // What the parallel part of the contact evaluation settles of one pair: compactly, every
  // number the serial part sums in pair order (the forces on the bodies, the ledger's
  // increments); and for a plastic-law contact, whose force waits for its grain's patch, the
  // overlap (the others' stays on the stack: a copy per pair would cost more memory traffic
  // than the threads save).
  struct DeferredOverlap {
    Vec2 ci, cj;      // the frame's offsets of i and j (centred on the smaller body)
    Overlap overlap;
  };
  struct PairSums {
    enum class Outcome : unsigned char { kBoxesApart, kRememberedApart, kFoundApart, kOverlapping };
    Outcome outcome = Outcome::kBoxesApart;
    bool ended = false;    // a contact that ended: `released` goes to the ledger
    bool plastic_law = false;  // applied after the grains' patches are known
    int i = 0, j = 0;      // the pair's bodies (so that the serial part reads no ContactPair)
    double fraction = 0.0; // overlap area over the reference area (the guard's measure)
    double chord = 0.0;    // the contact's chord (the plastic law's patch)
    Vec2 force_on_b;
    double torque_on_a = 0.0, torque_on_b = 0.0;
    // The ledger's increments, as settle_force computes them.
    double released = 0.0;
    ContactLosses losses;
  };

  // What the serial part needs of one block of pairs (kPairsPerChunk consecutive ones),
  // summed in pair order by the thread that settled them: the serial part then reads one
  // tally per block, not every pair's sums (which the settling thread writes again the next
  // step: a line read across cores and written back costs more than the pair). One cache line
  // each, so that two threads never write one line.
  struct alignas(64) BlockTally {
    PairOutcomes outcomes;
    double max_fraction = 0.0;
    // Released energy of ended contacts and the increments of the settled non-plastic ones.
    double released = 0.0;
    ContactLosses losses;
    int plastic_contacts = 0;  // overlapping plastic-law pairs (their forces wait)
    bool problem = false;      // a pair the guard stops on: the serial scan finds which
  };

  void compute_forces();
  // One pair's overlap and, unless the plastic law defers it, its contact force and tallies:
  // touches only the pair, `deferred` and `sums`, so that pairs can be settled on any thread.
  template <bool kPeriodic>
  void settle_pair(ContactPair& p, DeferredOverlap* deferred, PairSums& sums, double dt);
  ContactForce evaluate_pair(ContactPair& p, const Overlap& o, Vec2 ci, Vec2 cj, double dt,
                             double stiffness_share);
  // The pair's state after its force is known (energies stored, the last contact), and what
  // it adds to the ledger, in `sums`.
  void settle_force(ContactPair& p, const Overlap& o, Vec2 ci, const ContactForce& f, PairSums& sums,
                    double dt) const;
  // The serial part: a settled contact's sums added to its bodies' forces and to the ledger.
  void add_contact_sums(const PairSums& sums);
  // A block's pairs tallied (after they are settled, on the same thread); with `add_forces`
  // (one thread, blocks in order) their forces added to the bodies too.
  void tally_block(size_t begin, size_t end, BlockTally& tally, bool add_forces);
  void add_contact_force(const PairSums& sums);  // to both bodies, in place
  // The guard's checks of one settled contact (each throws SimulationError).
  bool overlap_too_deep(const PairSums& s) const;
  bool force_not_finite(const PairSums& s) const;
  void fail_overlap(const PairSums& s) const;
  void fail_force(const PairSums& s) const;
  // The pairs of blocks with a problem, in pair order: throws at the first, as a serial loop.
  void fail_at_first_problem();
  // Each moving body's contact force and torque: its settled non-plastic contacts summed in
  // pair order (body_pairs_), for the movers movers_[begin, end).
  void gather_contact_forces(size_t begin, size_t end);
  void index_body_pairs();  // body_pair_start_ and body_pairs_ from the pair list
  int patch_owner(int i, int j) const;
  void end_contact(ContactPair& p);
  // end_contact's part that touches only the pair: resets it, returns what it stored.
  static double release_contact(ContactPair& p);
  template <bool kPeriodic>
  void compute_contact_forces();
  void tally_prescribed_work();
  void update_rotated_shapes();
  // The integrator's loops (and the accelerations') split by the movers of each thread's
  // share: Integrator::PartRunner.
  double over_mover_parts(const DofRanges& ranges, const Integrator::Part& part);
  void turn_shape(int i);  // rotated_shape_[i] and rotated_box_[i] from local_shape_[i] and phi
  bool pair_list_stale();
  // What pair_list_stale finds in one chunk of movers: the farthest move since the list was
  // built, and the first mover (index into movers_) that turned while it cannot rotate, or
  // that moves more than the skin in one step.
  struct StaleCheck {
    double farthest2 = 0.0;
    size_t first_turned = kNone, first_tunnelling = kNone;
    static constexpr size_t kNone = ~size_t{0};
  };
  StaleCheck check_movers(size_t begin, size_t end) const;
  double step_motion(int i) const;
  void note_pair_laws();  // has_plastic_pairs_ and the body-pair index from the pair list
  void check_energy_growth();
  [[noreturn]] void fail(const std::string& quantity, const std::string& message,
                         double stable_dt) const;
  double pair_stable_dt(int i, int j) const;
  double suggested_dt() const;

  int n_ = 0;
  std::vector<BodySpec> specs_;
  WorldOptions options_;
  ContactModel contact_model_;  // options_.contact with its damping ratios, once
  TimeStepChoice time_step_;
  double time_ = 0.0;
  long long steps_ = 0;

  // State and its derivatives: [x..., y..., phi...].
  std::vector<double> q_, v_, a_, force_;
  // Per-degree-of-freedom inverse mass (0: not free) and per-body constants.
  std::vector<double> inverse_mass_;
  std::vector<double> mass_, inertia_, area_, circumradius_, contact_length_;
  std::vector<ConvexPolygon> local_shape_;    // vertices relative to the centroid at phi = 0
  std::vector<ConvexPolygon> rotated_shape_;  // local shapes turned by phi (no translation)
  std::vector<Aabb> rotated_box_;
  std::vector<char> rotates_;  // whether phi can change (for broad-phase boxes)
  std::vector<char> fixed_;    // kind == kFixed, compactly (the contact sums read it per pair)
  std::vector<int> movers_;    // bodies that can move at all: the only ones the skin watches
  std::vector<int> rotating_;  // bodies whose phi can change: the only shapes re-rotated per step
  std::vector<int> driven_;    // prescribed and load-controlled bodies: the drives' work
  DofRanges moving_dofs_;      // the movers' degrees of freedom, in runs
  double smallest_free_size_ = 0.0;
  double speed_scale_ = 1.0;

  std::unique_ptr<Integrator> integrator_;
  std::unique_ptr<Modules> modules_;

  // The pair list and the positions it was built at.
  std::vector<ContactPair> pairs_;
  std::vector<double> q_at_build_;
  double skin_ = 0.0;
  long long rebuilds_ = 0;

  // Each pair's settled outcome and plastic-law overlap (parallel to pairs_), the step's
  // threads (the calling one alone for one).
  std::vector<PairSums> sums_;
  std::vector<DeferredOverlap> deferred_overlaps_;
  bool has_plastic_pairs_ = false;  // of the pair list as built or restored
  std::vector<BlockTally> block_tallies_;
  std::vector<double> part_maxima_;  // over_mover_parts' per chunk
  std::vector<StaleCheck> stale_checks_;  // pair_list_stale's per chunk
  // Bodies per chunk of the parallel parts over bodies: a few cache lines of each array.
  static constexpr size_t kBodiesPerChunk = 128;
  // The pairs of each body that moves, in pair order, as 2 k + (0 if it is the pair's i,
  // 1 if its j): body b's are body_pairs_[body_pair_start_[b] .. body_pair_start_[b + 1]).
  std::vector<int> body_pair_start_;
  std::vector<int> body_pairs_;
  std::unique_ptr<StepThreads> threads_;
  // Plastic-law contacts of this evaluation (indices into pairs_), applied once their grains'
  // patches are known, and each grain's patch chord (reset after use; patch_owners_ lists the
  // ones set).
  std::vector<size_t> deferred_;
  std::vector<double> patch_chord_;
  std::vector<int> patch_owners_;

  bool priming_ = false;  // the force evaluation before the first step: no history, no tallies
  EnergyLedger ledger_;
  StepErrorEstimate max_error_;
  double max_overlap_fraction_ = 0.0;
  StepProfile profile_;
  PairOutcomes pair_outcomes_;
};

}  // namespace kerf
