#include "kerf/spec/scene_defaults.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>

#include "contact/pair_parameters.h"
#include "scene/grit.h"
#include "kerf/spec/scene_error.h"
#include "kerf/util/format.h"

namespace kerf {

namespace v1 = kerf::v1;

v1::Scene resolve_defaults(v1::Scene s) {
  if (!s.has_seed()) s.set_seed(1);
  v1::Window* w = s.mutable_window();
  if (!w->has_length_um()) w->set_length_um(500.0);

  v1::Grains* g = s.mutable_grains();
  if (!g->has_count()) g->set_count(40);
  if (!g->has_grit() && !g->has_lognormal_mu()) g->set_grit("F500");
  if (!g->has_material()) g->set_material("SiC");
  if (!g->has_lloyd_iterations()) g->set_lloyd_iterations(2);
  // The truncation: the grit's physical range (docs/model.md section 5). A user's
  // distribution is truncated only where it says so.
  if (!g->has_lognormal_mu()) {
    if (const std::optional<Grit> grit = find_grit(g->grit())) {
      if (!g->has_min_size_um()) g->set_min_size_um(0.5 * grit->sizes.ds94_um);
      if (!g->has_max_size_um()) g->set_max_size_um(1.3 * grit->sizes.ds3_um);
    }
  }
  if (!g->has_size_distribution()) {
    g->set_size_distribution(g->has_lognormal_mu() && !(g->has_min_size_um() && g->has_max_size_um())
                                 ? "lognormal"
                                 : "truncated_lognormal");
  }

  v1::Wire* wire = s.mutable_wire();
  if (!wire->has_speed_m_per_s()) wire->set_speed_m_per_s(10.0);
  if (!wire->has_pressure_pa()) wire->set_pressure_pa(1.0e5);
  if (!wire->has_slice_depth_um()) wire->set_slice_depth_um(0.0);  // ds50 of the grit
  if (!wire->has_thickness_um()) wire->set_thickness_um(120.0);
  if (!wire->has_material()) wire->set_material("steel");

  v1::Surface* surface = s.mutable_surface();
  if (!surface->has_block_length_um()) surface->set_block_length_um(25.0);
  if (!surface->has_block_height_um()) surface->set_block_height_um(25.0);
  if (!surface->has_material()) surface->set_material("Si");
  if (!surface->has_piece_capacity()) {
    const double blocks = std::max(1.0, std::round(w->length_um() / surface->block_length_um()));
    surface->set_piece_capacity(static_cast<uint32_t>(64 * blocks));
  }

  v1::Slurry* slurry = s.mutable_slurry();
  if (!slurry->has_enabled()) slurry->set_enabled(true);
  if (!slurry->has_viscosity_pa_s()) slurry->set_viscosity_pa_s(0.06);
  if (!slurry->has_density_kg_per_m3()) slurry->set_density_kg_per_m3(1120.0);
  if (!slurry->has_drag_coefficient()) slurry->set_drag_coefficient(1.1);
  if (!slurry->has_slip_includes_rotation()) slurry->set_slip_includes_rotation(true);
  if (!slurry->has_drag_law()) slurry->set_drag_law("flat_plate");

  v1::Fracture* f = s.mutable_fracture();
  if (!f->has_enabled()) f->set_enabled(true);
  if (!f->has_critical_force_n()) f->set_critical_force_n(0.03);
  if (!f->has_crack_length_coefficient_um()) f->set_crack_length_coefficient_um(13.75);
  if (!f->has_crack_length_exponent()) f->set_crack_length_exponent(0.85);
  if (!f->has_plastic_zone_factor()) f->set_plastic_zone_factor(2.65);
  if (!f->has_indenter_half_angle_deg()) f->set_indenter_half_angle_deg(45.0);
  if (!f->has_vickers_factor()) f->set_vickers_factor(2.0);
  if (!f->has_median_crack_factor()) f->set_median_crack_factor(1.0 / 7.0);
  if (!f->has_lateral_length_meaning()) f->set_lateral_length_meaning("half_length");
  if (!f->has_event_hysteresis()) f->set_event_hysteresis(0.01);
  if (!f->has_event_rule()) f->set_event_rule("grain");
  if (!f->has_event_force()) f->set_event_force("elastic");

  v1::Contact* c = s.mutable_contact();
  if (!c->has_normal_restitution()) c->set_normal_restitution(0.5);
  // Five times the paper's Y d / 10 (docs/model.md section 2.2): stiff enough that the yielding
  // silicon is the softest element between wire and surface, and a flat SiC face at about its
  // own modulus; the rate does not depend on it (docs/results.md).
  if (!c->has_stiffness_size_fraction()) c->set_stiffness_size_fraction(0.5);
  if (!c->has_stiffness_rule()) c->set_stiffness_rule("series");
  if (!c->has_friction_rule()) c->set_friction_rule("minimum");
  if (!c->has_clamp_tensile_normal_force()) c->set_clamp_tensile_normal_force(true);
  if (!c->has_damping_sizing()) c->set_damping_sizing("contact_stiffness");
  if (!c->has_surface_law()) c->set_surface_law("plastic");

  v1::Numerics* n = s.mutable_numerics();
  if (!n->has_integrator()) n->set_integrator("velocity_verlet");
  if (!n->has_time_step_s()) n->set_time_step_s(0.0);
  if (!n->has_steps_per_collision()) n->set_steps_per_collision(50);
  if (!n->has_threads()) n->set_threads(1);

  v1::Run* r = s.mutable_run();
  if (!r->has_sim_time_s()) r->set_sim_time_s(1e-4);
  if (!r->has_wall_time_limit_s()) r->set_wall_time_limit_s(0.0);
  if (!r->has_target_rel_error()) r->set_target_rel_error(0.0);
  if (!r->has_warmup()) r->set_warmup("wire_settled");
  if (!r->has_warmup_s()) r->set_warmup_s(0.0);
  if (!r->has_rate_estimator()) r->set_rate_estimator("event_log");

  v1::Output* o = s.mutable_output();
  if (!o->has_snapshot_interval_s()) o->set_snapshot_interval_s(1e-7);
  if (!o->has_progress_interval_s()) o->set_progress_interval_s(1.0);
  return s;
}

namespace {

// An interval with open or closed ends, printed as the message says it.
struct Range {
  double lo, hi;
  bool lo_open, hi_open;
  const char* unit;

  bool contains(double x) const {
    return std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  }
  std::string text() const {
    return std::string(lo_open ? "(" : "[") + format_number(lo) + ", " + format_number(hi) +
           (hi_open ? ")" : "]") + (*unit ? " " : "") + unit;
  }
};

void check(const char* path, double value, Range range) {
  if (!range.contains(value)) {
    throw SceneError(path, std::string(path) + " = " + format_number(value) +
                               " is out of range; allowed " + range.text());
  }
}

void check_name(const char* path, const std::string& value, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw SceneError(path, std::string(path) + " = '" + value + "' is not known; allowed: " + list);
}

void check_material(const char* path, const std::string& value) {
  check_name(path, value, {"SiC", "steel", "Si"});
}

}  // namespace

void validate_scene(const v1::Scene& s) {
  check("window.length_um", s.window().length_um(), {20.0, 1e5, false, false, "um"});

  const v1::Grains& g = s.grains();
  check("grains.count", g.count(), {1.0, 4000.0, false, false, ""});
  if (g.has_lognormal_mu() != g.has_lognormal_sigma()) {
    throw SceneError(g.has_lognormal_mu() ? "grains.lognormal_sigma" : "grains.lognormal_mu",
                     "grains.lognormal_mu and grains.lognormal_sigma go together: give both or neither");
  }
  double median_um = 0.0;
  if (g.has_lognormal_mu()) {
    check("grains.lognormal_mu", g.lognormal_mu(), {-2.0, 6.0, false, false, "(ln um)"});
    check("grains.lognormal_sigma", g.lognormal_sigma(), {0.0, 2.0, true, false, ""});
    median_um = std::exp(g.lognormal_mu());
  } else {
    const std::optional<Grit> grit = find_grit(g.grit());
    if (!grit) {
      throw SceneError("grains.grit", "grains.grit = '" + g.grit() + "' is not known; allowed: " + known_grit_names());
    }
    median_um = grit->sizes.ds50_um;
  }
  check_material("grains.material", g.material());
  check("grains.lloyd_iterations", g.lloyd_iterations(), {0.0, 50.0, false, false, ""});
  check_name("grains.size_distribution", g.size_distribution(), {"truncated_lognormal", "lognormal"});
  if (g.size_distribution() == "truncated_lognormal") {
    if (!g.has_min_size_um() || !g.has_max_size_um()) {
      throw SceneError(g.has_min_size_um() ? "grains.max_size_um" : "grains.min_size_um",
                       "grains.size_distribution = 'truncated_lognormal' with a user's lognormal needs "
                       "grains.min_size_um and grains.max_size_um");
    }
    check("grains.min_size_um", g.min_size_um(), {0.0, median_um, false, true, "um (below the median)"});
    check("grains.max_size_um", g.max_size_um(), {median_um, 1e4, true, false, "um (above the median)"});
  }
  // The window must hold the grains: ten median grains per ten of their sizes of window,
  // and no grain may reach across half the window (the periodic minimum image).
  const double needed_um = g.count() * median_um / 10.0;
  if (s.window().length_um() < needed_um || s.window().length_um() < 8.0 * median_um) {
    throw SceneError("window.length_um", "window.length_um = " + format_number(s.window().length_um()) +
                                             " cannot hold grains.count = " + std::to_string(g.count()) +
                                             " grains of median size " + format_number(median_um) +
                                             " um; it needs at least " +
                                             format_number(std::max(needed_um, 8.0 * median_um)) + " um");
  }

  const v1::Wire& w = s.wire();
  check("wire.speed_m_per_s", w.speed_m_per_s(), {0.0, 100.0, true, false, "m/s"});
  check("wire.pressure_pa", w.pressure_pa(), {0.0, 1e8, true, false, "Pa"});
  check("wire.slice_depth_um", w.slice_depth_um(), {0.0, 1000.0, false, false, "um (0: ds50 of the grit)"});
  check("wire.thickness_um", w.thickness_um(), {0.0, 1e4, true, false, "um"});
  check_material("wire.material", w.material());

  const v1::Surface& surface = s.surface();
  check("surface.block_length_um", surface.block_length_um(), {1.0, s.window().length_um(), false, false, "um"});
  check("surface.block_height_um", surface.block_height_um(), {1.0, 1000.0, false, false, "um"});
  check_material("surface.material", surface.material());
  check("surface.piece_capacity", surface.piece_capacity(), {1.0, 1e5, false, false, ""});

  const v1::Slurry& slurry = s.slurry();
  check("slurry.viscosity_pa_s", slurry.viscosity_pa_s(), {0.0, 10.0, true, false, "Pa s"});
  check("slurry.density_kg_per_m3", slurry.density_kg_per_m3(), {0.0, 2e4, true, false, "kg/m^3"});
  check("slurry.drag_coefficient", slurry.drag_coefficient(), {0.0, 10.0, true, false, ""});
  check_name("slurry.drag_law", slurry.drag_law(), {"flat_plate", "schiller_naumann"});

  const v1::Fracture& f = s.fracture();
  check("fracture.critical_force_n", f.critical_force_n(), {0.0, 10.0, true, false, "N"});
  check("fracture.crack_length_coefficient_um", f.crack_length_coefficient_um(), {0.0, 1e4, true, false, "um/N^n"});
  check("fracture.crack_length_exponent", f.crack_length_exponent(), {0.0, 2.0, true, false, ""});
  check("fracture.plastic_zone_factor", f.plastic_zone_factor(), {0.0, 100.0, true, false, ""});
  check("fracture.indenter_half_angle_deg", f.indenter_half_angle_deg(), {0.0, 90.0, true, true, "deg"});
  check("fracture.vickers_factor", f.vickers_factor(), {0.0, 100.0, true, false, ""});
  check("fracture.median_crack_factor", f.median_crack_factor(), {0.0, 10.0, true, false, ""});
  check_name("fracture.lateral_length_meaning", f.lateral_length_meaning(), {"half_length", "full_length"});
  check("fracture.event_hysteresis", f.event_hysteresis(), {0.0, 1.0, false, true, ""});
  check_name("fracture.event_rule", f.event_rule(), {"grain", "rising_peaks", "first_peak"});
  check_name("fracture.event_force", f.event_force(), {"elastic", "total"});

  const v1::Contact& c = s.contact();
  check("contact.normal_restitution", c.normal_restitution(), {0.0, 1.0, true, false, "(0 would be over-damped)"});
  check("contact.stiffness_size_fraction", c.stiffness_size_fraction(), {0.0, 10.0, true, false, ""});
  check_name("contact.stiffness_rule", c.stiffness_rule(), {"series", "arithmetic_mean"});
  check_name("contact.friction_rule", c.friction_rule(), {"minimum", "arithmetic_mean"});
  check_name("contact.damping_sizing", c.damping_sizing(), {"contact_stiffness", "normal_stiffness"});
  check_name("contact.surface_law", c.surface_law(), {"plastic", "area"});
  if (c.damping_sizing() == "contact_stiffness" && c.clamp_tensile_normal_force()) {
    check("contact.normal_restitution", c.normal_restitution(),
          {minimum_clamped_restitution(), 1.0, false, false,
           "(with contact_stiffness damping and the clamp, no flat face rebounds slower)"});
  }

  const v1::Numerics& n = s.numerics();
  check_name("numerics.integrator", n.integrator(), {"velocity_verlet", "gear5"});
  check("numerics.time_step_s", n.time_step_s(), {0.0, 1e-6, false, false, "s (0: automatic)"});
  check("numerics.steps_per_collision", n.steps_per_collision(), {4.0, 1e4, false, false, ""});
  check("numerics.threads", n.threads(), {0.0, 256.0, false, false, "(0: every core)"});

  const v1::Run& r = s.run();
  check("run.sim_time_s", r.sim_time_s(), {0.0, 1.0, true, false, "s"});
  check("run.wall_time_limit_s", r.wall_time_limit_s(), {0.0, 1e7, false, false, "s (0: none)"});
  check("run.target_rel_error", r.target_rel_error(), {0.0, 1.0, false, true, "(0: none)"});
  check_name("run.warmup", r.warmup(), {"wire_settled", "fixed"});
  check_name("run.rate_estimator", r.rate_estimator(), {"event_log", "batch_means"});
  check("run.warmup_s", r.warmup_s(), {0.0, r.sim_time_s(), false, true, "s (below run.sim_time_s)"});

  const v1::Output& o = s.output();
  check("output.snapshot_interval_s", o.snapshot_interval_s(), {0.0, 1.0, false, false, "s (0: none)"});
  check("output.progress_interval_s", o.progress_interval_s(), {0.0, 3600.0, true, false, "s"});
}

}  // namespace kerf
