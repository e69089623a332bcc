// The reference scene as kerf-sim runs it: its automatic time step against the rule worked by
// hand over every pair (docs/model.md section 8), and a pinned digest of a short run with the
// slurry and fracture on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "contact/restitution.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "spec/scene_to_world.h"

namespace kerf {
namespace {

kerf::v1::Scene reference() {
  return resolve_defaults(load_scene_file(std::string(KERF_SCENES_DIR) + "/reference.json"));
}

double plane_strain(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// omega of a free body on a spring k_eff against a partner of mass m_partner (inf: a wall).
double omega(const World& w, int body, double k_eff, double m_partner) {
  const double m = w.mass(body);
  const double m_eff = std::isinf(m_partner) ? m : m * m_partner / (m + m_partner);
  const double r = w.circumradius(body);
  return std::sqrt(std::max(k_eff / m_eff, k_eff * r * r / w.moment_of_inertia(body)));
}

TEST(ReferenceScene, TimeStepIsTheStiffestPairByHand) {
  const kerf::v1::Scene scene = reference();
  const WireSawScene s = build_wire_saw_scene(wire_saw_spec(scene));
  const World w(s.bodies, s.options);
  const Material& sic = builtin_material("SiC");
  const Material& si = builtin_material("Si");
  const Material& steel = builtin_material("steel");
  const double f = scene.contact().stiffness_size_fraction();
  auto series = [](double a, double b) { return a * b / (a + b); };
  double fastest = 0.0;
  std::pair<int, int> pair{-1, -1};  // the stiffest pair (any surface block stands for them all)
  for (int g = s.first_grain; g < s.first_grain + s.grain_count; ++g) {
    const double d = w.spec(g).stiffness_size;
    // On the silicon: the plastic law's elastic branch, E* D with D the grain's depth.
    const double on_surface = omega(w, g, plane_strain(sic, si) * d, INFINITY);
    // Under the wire (load-controlled: its y-mass): the area law, the wire taking the grain's d and a_i.
    const double k_wire = series(sic.youngs_modulus * d * f, steel.youngs_modulus * d * f);
    const double chord_wire = 2.0 * std::min(w.circumradius(g), w.circumradius(s.wire));
    const double on_wire = omega(w, g, k_wire * chord_wire / (2.0 * w.contact_length(g)), w.contact_mass(s.wire));
    if (on_surface > fastest) fastest = on_surface, pair = {g, s.first_surface};
    if (on_wire > fastest) fastest = on_wire, pair = {g, s.wire};
    // Against every other grain: the area law, SiC on SiC.
    for (int h = s.first_grain; h < s.first_grain + s.grain_count; ++h) {
      if (h == g) continue;
      const double dh = w.spec(h).stiffness_size;
      const double k = series(sic.youngs_modulus * d * f, sic.youngs_modulus * dh * f);
      const double chord = 2.0 * std::min(w.circumradius(g), w.circumradius(h));
      const double against = omega(w, g, k * chord / (w.contact_length(g) + w.contact_length(h)), w.mass(h));
      if (against > fastest) fastest = against, pair = {g, h};
    }
  }
  const double zeta = damping_ratio_for_power_law(0.5, 1.0, true);
  const double t_c = std::numbers::pi / (fastest * std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(w.time_step_choice().contact_time, t_c, 1e-9 * t_c) << w.time_step_choice().reason;
  EXPECT_NEAR(w.dt(), t_c / 50.0, 1e-9 * t_c);
  // The reason names the pair.
  const std::string& reason = w.time_step_choice().reason;
  EXPECT_NE(reason.find("body " + std::to_string(pair.first) + " ("), std::string::npos) << reason;
  if (pair.second == s.first_surface) {
    EXPECT_NE(reason.find("('surface "), std::string::npos) << reason;
  } else {
    EXPECT_NE(reason.find("body " + std::to_string(pair.second) + " ("), std::string::npos) << reason;
  }
}

// The pinned digest of 16 us of the reference scene at 20 m/s, with the slurry and fracture on:
// the one sanctioned number taken from the program's own output. It changes whenever the
// physics, the integrators, the time-step rule, the scene's construction or the digest's
// layout change: update it deliberately, in the same commit, and say why in its message.
constexpr const char* kPinnedDigest = "5d53844915c6bc8d";

// 60 us of the reference scene as it is (10 m/s): long enough that grains press on the
// silicon across many pieces, so that plastic-law contacts sit in every block of the pair
// list (the first 16 us touch only the first block's). Taken from the program's output
// before the threads of the step shared out the tallies, the forces and the integration.
constexpr const char* kPinnedDigestOnTheSilicon = "e56cf57bbaa18ba2";

// The reference scene at `speed` m/s for `sim_time` s, on `threads` threads of the step.
RunResult reference_run(double speed, double sim_time, int threads) {
  kerf::v1::Scene scene = reference();
  scene.mutable_wire()->set_speed_m_per_s(speed);
  scene.mutable_run()->set_sim_time_s(sim_time);
  scene.mutable_output()->set_snapshot_interval_s(0.0);
  scene.mutable_numerics()->set_threads(threads);
  return run_scene(scene, RunControl{});
}

RunResult pinned_run(int threads) { return reference_run(20.0, 1.6e-5, threads); }

TEST(ReferenceScene, PinnedDigestWithSlurryAndFracture) {
  const RunResult r = pinned_run(1);
  ASSERT_EQ(r.stop_reason, "sim_time") << r.error;
  EXPECT_GE(r.removal_events, 3) << "the digest should cover fracture";
  EXPECT_EQ(r.state_digest, kPinnedDigest);
}

// The same run on 2 and 3 threads of the step: the same bits (numerics.threads is not physics).
TEST(ReferenceScene, SameDigestOnTwoAndThreeThreads) {
  for (int threads : {2, 3}) {
    const RunResult r = pinned_run(threads);
    ASSERT_EQ(r.stop_reason, "sim_time") << r.error;
    EXPECT_EQ(r.state_digest, kPinnedDigest) << threads << " threads";
  }
}

// Once the grains are on the silicon: the pinned bits on 1 and on 2 threads.
TEST(ReferenceScene, PinnedDigestOnTheSiliconOnOneAndTwoThreads) {
  for (int threads : {1, 2}) {
    const RunResult r = reference_run(10.0, 6e-5, threads);
    ASSERT_EQ(r.stop_reason, "sim_time") << r.error;
    EXPECT_GE(r.removal_events, 10) << "the digest should cover the grains' work on the silicon";
    EXPECT_EQ(r.state_digest, kPinnedDigestOnTheSilicon) << threads << " threads";
  }
}

}  // namespace
}  // namespace kerf
