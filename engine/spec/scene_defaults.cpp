#include "kerf/spec/scene_defaults.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "contact/pair_parameters.h"
#include "scene/grit.h"
#include "spec/declared_parameters.h"
#include "spec/number_range.h"
#include "kerf/spec/scene_error.h"
#include "kerf/util/format.h"

namespace kerf {

// The defaults that follow from other fields; every other default is its field's (param)
// option, filled first, so that these see the window and blocks they depend on.
v1::Scene resolve_defaults(v1::Scene s) {
  fill_declared_defaults(s);

  v1::Grains* g = s.mutable_grains();
  // A user's distribution replaces the grit's sizes: no grit then.
  if (!g->has_grit() && !g->has_lognormal_mu()) g->set_grit("F500");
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
                                 ? v1::Grains::SizeDistribution::lognormal
                                 : v1::Grains::SizeDistribution::truncated_lognormal);
  }

  // 64 slots for each block of the window (why 64: the field's doc in scene.proto), so the
  // capacity follows the window's length and the blocks' size.
  v1::Surface* surface = s.mutable_surface();
  if (!surface->has_piece_capacity()) {
    const double blocks = std::max(1.0, std::round(s.window().length_um() / surface->block_length_um()));
    surface->set_piece_capacity(static_cast<uint32_t>(64 * blocks));
  }
  return s;
}

// Each field against its own declared range first; then what depends on other fields.
void validate_scene(const v1::Scene& s) {
  check_declared_limits(s);

  const v1::Grains& g = s.grains();
  if (g.has_lognormal_mu() != g.has_lognormal_sigma()) {
    throw SceneError(g.has_lognormal_mu() ? "grains.lognormal_sigma" : "grains.lognormal_mu",
                     "grains.lognormal_mu and grains.lognormal_sigma go together: give both or neither");
  }
  // The grit is a name of the engine's table, needed only without a user's distribution.
  double median_um = 0.0;
  if (g.has_lognormal_mu()) {
    median_um = std::exp(g.lognormal_mu());
  } else {
    const std::optional<Grit> grit = find_grit(g.grit());
    if (!grit) {
      throw SceneError("grains.grit", "grains.grit = '" + g.grit() + "' is not known; allowed: " + known_grit_names());
    }
    median_um = grit->sizes.ds50_um;
  }
  // The truncation must leave the median inside.
  if (g.size_distribution() == v1::Grains::SizeDistribution::truncated_lognormal) {
    if (!g.has_min_size_um() || !g.has_max_size_um()) {
      throw SceneError(g.has_min_size_um() ? "grains.max_size_um" : "grains.min_size_um",
                       "grains.size_distribution = 'truncated_lognormal' with a user's lognormal needs "
                       "grains.min_size_um and grains.max_size_um");
    }
    check_in_range("grains.min_size_um", g.min_size_um(), {0.0, median_um, false, true, "um (below the median)"});
    check_in_range("grains.max_size_um", g.max_size_um(), {median_um, 1e4, true, false, "um (above the median)"});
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

  // A block no longer than the window.
  const v1::Surface& surface = s.surface();
  check_in_range("surface.block_length_um", surface.block_length_um(),
                 {1.0, s.window().length_um(), false, false, "um"});

  // With the clamp, damping sized on the contact's stiffness cannot slow a flat face's rebound
  // below minimum_clamped_restitution() (docs/model.md section 2.3).
  const v1::Contact& c = s.contact();
  if (c.damping_sizing() == v1::Contact::DampingSizing::contact_stiffness && c.clamp_tensile_normal_force()) {
    check_in_range("contact.normal_restitution", c.normal_restitution(),
                   {minimum_clamped_restitution(), 1.0, false, false,
                    "(with contact_stiffness damping and the clamp, no flat face rebounds slower)"});
  }

  // A time step of its own is one a run can take: 1e-300 s would ask 1e296 steps of a
  // millisecond's run, and run until someone stops it.
  const double dt = s.numerics().time_step_s();
  if (dt != 0.0) {
    check_in_range("numerics.time_step_s", dt, {1e-12, 1e-6, false, false, "s (or 0: automatic)"});
  }

  // The warm-up must end before the run does.
  const v1::Run& r = s.run();
  check_in_range("run.warmup_s", r.warmup_s(), {0.0, r.sim_time_s(), false, true, "s (below run.sim_time_s)"});
}

}  // namespace kerf
