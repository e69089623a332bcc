// The scene message: files, defaults, overrides, validation, and the canonical text.
#include <gtest/gtest.h>

#include <string>

#include "kerf/spec/canonical_json.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_error.h"
#include "kerf/spec/scene_file.h"
#include "spec/scene_to_world.h"

namespace kerf {
namespace {

kerf::v1::Scene resolved(const std::string& json) {
  return resolve_defaults(parse_scene_json(json, "test"));
}

// The message of the SceneError thrown by `f`, or "" if none.
template <class F>
std::string error_of(F&& f, std::string* path = nullptr) {
  try {
    f();
  } catch (const SceneError& e) {
    if (path != nullptr) *path = e.path();
    return e.what();
  }
  return "";
}

TEST(SceneFile, ReferenceSceneIsThePapersExample) {
  const kerf::v1::Scene s = resolve_defaults(load_scene_file(std::string(KERF_SCENES_DIR) + "/reference.json"));
  EXPECT_NO_THROW(validate_scene(s));
  EXPECT_EQ(s.grains().grit(), "F500");
  EXPECT_EQ(s.grains().count(), 40u);
  EXPECT_EQ(s.window().length_um(), 500.0);
  EXPECT_EQ(s.wire().speed_m_per_s(), 10.0);
  EXPECT_EQ(s.wire().pressure_pa(), 1.0e5);
  EXPECT_TRUE(s.slurry().enabled());
  EXPECT_TRUE(s.fracture().enabled());
  // Defaults the file leaves out are the paper's (Table 2) and the model's choices.
  EXPECT_EQ(s.slurry().viscosity_pa_s(), 0.06);
  EXPECT_EQ(s.fracture().critical_force_n(), 0.03);
  EXPECT_EQ(s.contact().normal_restitution(), 0.5);
}

TEST(SceneFile, EverySmallSceneLoadsAndValidates) {
  for (const char* name : {"single_grain_rolling", "fluid_only", "fracture_only"}) {
    const std::string path = std::string(KERF_SCENES_DIR) + "/" + name + ".json";
    EXPECT_NO_THROW(validate_scene(resolve_defaults(load_scene_file(path)))) << name;
  }
}

TEST(SceneFile, UnknownKeysAreErrorsNotIgnored) {
  const std::string message = error_of([] { parse_scene_json(R"({"wire": {"sped_m_per_s": 3}})", "f.json"); });
  EXPECT_NE(message.find("f.json"), std::string::npos) << message;
  EXPECT_NE(message.find("sped_m_per_s"), std::string::npos) << message;
  EXPECT_NE(error_of([] { parse_scene_json("{ not json", "f.json"); }), "");
}

TEST(SceneFile, MissingFileNamesThePath) {
  EXPECT_NE(error_of([] { load_scene_file("/no/such/scene.json"); }).find("/no/such/scene.json"), std::string::npos);
}

TEST(Overrides, SetByDottedPath) {
  kerf::v1::Scene s;
  apply_override(s, "wire.speed_m_per_s=20");
  apply_override(s, "grains.count=12");
  apply_override(s, "grains.grit=F800");
  apply_override(s, "slurry.enabled=false");
  apply_override(s, "seed=99");
  EXPECT_EQ(s.wire().speed_m_per_s(), 20.0);
  EXPECT_EQ(s.grains().count(), 12u);
  EXPECT_EQ(s.grains().grit(), "F800");
  EXPECT_FALSE(s.slurry().enabled());
  EXPECT_EQ(s.seed(), 99u);
}

TEST(Overrides, BadKeysAndValuesAreNamed) {
  kerf::v1::Scene s;
  std::string path;
  std::string m = error_of([&] { apply_override(s, "wire.speeed=3"); }, &path);
  EXPECT_NE(m.find("unknown key 'wire.speeed'"), std::string::npos) << m;
  EXPECT_NE(m.find("speed_m_per_s"), std::string::npos) << m;  // lists what exists there
  m = error_of([&] { apply_override(s, "wire.speed_m_per_s=fast"); });
  EXPECT_NE(m.find("wire.speed_m_per_s"), std::string::npos) << m;
  EXPECT_NE(error_of([&] { apply_override(s, "grains.count=-3"); }), "");
  EXPECT_NE(error_of([&] { apply_override(s, "slurry.enabled=yes"); }), "");
  EXPECT_NE(error_of([&] { apply_override(s, "wire=3"); }), "");
  EXPECT_NE(error_of([&] { apply_override(s, "noequals"); }), "");
}

TEST(Validation, OutOfRangeNamesPathValueAndRange) {
  struct Case {
    const char* set;
    const char* path;
    const char* range;
  };
  for (const Case& c : {Case{"wire.speed_m_per_s=-1", "wire.speed_m_per_s", "(0, 100] m/s"},
                        Case{"wire.pressure_pa=0", "wire.pressure_pa", "(0, 1e+08] Pa"},
                        Case{"grains.count=0", "grains.count", "[1, 4000]"},
                        Case{"run.sim_time_s=nan", "run.sim_time_s", "(0, 1] s"},
                        Case{"contact.normal_restitution=0", "contact.normal_restitution", "(0, 1]"},
                        Case{"numerics.steps_per_collision=2", "numerics.steps_per_collision", "[4, 10000]"}}) {
    kerf::v1::Scene s;
    apply_override(s, c.set);
    std::string path;
    const std::string m = error_of([&] { validate_scene(resolve_defaults(s)); }, &path);
    EXPECT_EQ(path, c.path) << m;
    EXPECT_NE(m.find(c.range), std::string::npos) << m;
  }
}

// A time step of its own is 0 (automatic) or one a run can take: a typo cannot ask forever.
TEST(Validation, ATimeStepOfItsOwnIsAtLeastAPicosecond) {
  for (const char* accepted : {"numerics.time_step_s=0", "numerics.time_step_s=1e-12", "numerics.time_step_s=1e-6"}) {
    kerf::v1::Scene s;
    apply_override(s, accepted);
    EXPECT_NO_THROW(validate_scene(resolve_defaults(s))) << accepted;
  }
  for (const char* refused : {"numerics.time_step_s=1e-300", "numerics.time_step_s=9e-13", "numerics.time_step_s=-1e-9",
                              "numerics.time_step_s=2e-6", "numerics.time_step_s=nan"}) {
    kerf::v1::Scene s;
    apply_override(s, refused);
    std::string path;
    const std::string m = error_of([&] { validate_scene(resolve_defaults(s)); }, &path);
    EXPECT_EQ(path, "numerics.time_step_s") << refused;
    EXPECT_NE(m.find("[1e-12, 1e-06] s (or 0: automatic)"), std::string::npos) << m;
  }
}

TEST(Validation, NamesAndCombinations) {
  std::string path;
  std::string m = error_of([] { validate_scene(resolved(R"({"grains": {"grit": "F12345"}})")); }, &path);
  EXPECT_EQ(path, "grains.grit");
  EXPECT_NE(m.find("F500"), std::string::npos) << m;  // lists the known grits
  m = error_of([] { validate_scene(resolved(R"({"numerics": {"integrator": "euler"}})")); }, &path);
  EXPECT_NE(m.find("velocity_verlet"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"grains": {"lognormal_mu": 2.5}})")); }, &path);
  EXPECT_EQ(path, "grains.lognormal_sigma") << m;
  // 400 F500 grains do not fit a 100 um window.
  m = error_of([] { validate_scene(resolved(R"({"window": {"length_um": 100}, "grains": {"count": 400}})")); }, &path);
  EXPECT_EQ(path, "window.length_um") << m;
}

TEST(Validation, FractureChoicesAreNamed) {
  std::string path;
  std::string m = error_of([] { validate_scene(resolved(R"({"fracture": {"event_hysteresis": 1}})")); }, &path);
  EXPECT_EQ(path, "fracture.event_hysteresis");
  EXPECT_NE(m.find("[0, 1)"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"fracture": {"event_rule": "every_step"}})")); }, &path);
  EXPECT_EQ(path, "fracture.event_rule");
  EXPECT_NE(m.find("grain, rising_peaks, first_peak"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"fracture": {"lateral_length_meaning": "quarter"}})")); }, &path);
  EXPECT_EQ(path, "fracture.lateral_length_meaning");
  EXPECT_NE(m.find("half_length, full_length"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"fracture": {"event_force": "viscous"}})")); }, &path);
  EXPECT_EQ(path, "fracture.event_force");
  EXPECT_NE(m.find("elastic, total"), std::string::npos) << m;
}

TEST(Validation, ContactAndSizeChoicesAreNamed) {
  std::string path;
  std::string m = error_of([] { validate_scene(resolved(R"({"contact": {"surface_law": "hertz"}})")); }, &path);
  EXPECT_EQ(path, "contact.surface_law");
  EXPECT_NE(m.find("plastic, area"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"contact": {"damping_sizing": "mass"}})")); }, &path);
  EXPECT_EQ(path, "contact.damping_sizing");
  EXPECT_NE(m.find("contact_stiffness, normal_stiffness"), std::string::npos) << m;
  // With the clamp, no flat face rebounds slower than 0.136, however damped.
  m = error_of([] { validate_scene(resolved(R"({"contact": {"normal_restitution": 0.1}})")); }, &path);
  EXPECT_EQ(path, "contact.normal_restitution");
  EXPECT_NE(m.find("[0.136, 1]"), std::string::npos) << m;
  EXPECT_NO_THROW(validate_scene(resolved(
      R"({"contact": {"normal_restitution": 0.1, "damping_sizing": "normal_stiffness"}})")));
  m = error_of([] { validate_scene(resolved(R"({"grains": {"max_size_um": 5}})")); }, &path);
  EXPECT_EQ(path, "grains.max_size_um");
  EXPECT_NE(m.find("above the median"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"grains": {"lognormal_mu": 2.5, "lognormal_sigma": 0.5,)"
                                            R"( "size_distribution": "truncated_lognormal"}})")); }, &path);
  EXPECT_EQ(path, "grains.min_size_um");
  m = error_of([] { validate_scene(resolved(R"({"run": {"warmup": "never"}})")); }, &path);
  EXPECT_EQ(path, "run.warmup");
  m = error_of([] { validate_scene(resolved(R"({"run": {"warmup": "fixed", "warmup_s": 2e-4}})")); }, &path);
  EXPECT_EQ(path, "run.warmup_s");
  EXPECT_NE(m.find("below run.sim_time_s"), std::string::npos) << m;
  m = error_of([] { validate_scene(resolved(R"({"slurry": {"drag_law": "stokes"}})")); }, &path);
  EXPECT_EQ(path, "slurry.drag_law");
}

// A grit's sizes are truncated to its physical range, ds94 / 2 to 1.3 ds3 (F500: 2.5 to 32.5 um);
// a user's lognormal is drawn whole unless a range is given.
TEST(Defaults, GrainSizesAreTruncatedToTheGritsRange) {
  const kerf::v1::Scene grit = resolved("{}");
  EXPECT_EQ(grit.grains().size_distribution(), kerf::v1::Grains::SizeDistribution::truncated_lognormal);
  EXPECT_DOUBLE_EQ(grit.grains().min_size_um(), 2.5);
  EXPECT_DOUBLE_EQ(grit.grains().max_size_um(), 32.5);
  const WireSawSpec spec = wire_saw_spec(grit);
  EXPECT_DOUBLE_EQ(spec.grain_size_range.min_um, 2.5);
  EXPECT_DOUBLE_EQ(spec.grain_size_range.max_um, 32.5);
  const kerf::v1::Scene user = resolved(R"({"grains": {"lognormal_mu": 2.5, "lognormal_sigma": 0.5}})");
  EXPECT_EQ(user.grains().size_distribution(), kerf::v1::Grains::SizeDistribution::lognormal);
  EXPECT_EQ(wire_saw_spec(user).grain_size_range.max_um, INFINITY);
  const kerf::v1::Scene old = resolved(R"({"grains": {"size_distribution": "lognormal"}})");
  EXPECT_EQ(wire_saw_spec(old).grain_size_range.min_um, 0.0);
}

TEST(SceneToEngine, FractureChoicesReachTheEngine) {
  const WireSawSpec defaults = wire_saw_spec(resolved("{}"));
  EXPECT_EQ(defaults.fracture_settings.indentation.lc_meaning, LateralLengthMeaning::kHalfLength);
  EXPECT_EQ(defaults.fracture_settings.events.hysteresis, 0.01);
  EXPECT_EQ(defaults.fracture_settings.scope, EventScope::kGrain);
  EXPECT_EQ(defaults.fracture_settings.event_force, EventForce::kElastic);
  EXPECT_EQ(defaults.world.contact.surface_law, SurfaceLaw::kPlastic);
  EXPECT_EQ(defaults.world.contact.damping_sizing, DampingSizing::kContactStiffness);
  const WireSawSpec chosen = wire_saw_spec(resolved(
      R"({"fracture": {"lateral_length_meaning": "full_length", "event_hysteresis": 0.05, "event_rule": "first_peak",)"
      R"( "event_force": "total"}, "contact": {"surface_law": "area", "damping_sizing": "normal_stiffness"}})"));
  EXPECT_EQ(chosen.fracture_settings.event_force, EventForce::kTotal);
  EXPECT_EQ(chosen.fracture_settings.scope, EventScope::kContact);
  EXPECT_EQ(chosen.world.contact.surface_law, SurfaceLaw::kArea);
  EXPECT_EQ(chosen.world.contact.damping_sizing, DampingSizing::kNormalStiffness);
  EXPECT_EQ(chosen.fracture_settings.indentation.lc_meaning, LateralLengthMeaning::kFullLength);
  EXPECT_EQ(chosen.fracture_settings.events.hysteresis, 0.05);
  EXPECT_EQ(chosen.fracture_settings.events.refire, EpisodeRefire::kNever);
  // A full-length lc cuts a fragment half as long at the same force.
  EXPECT_DOUBLE_EQ(fragment_half_length(0.05, chosen.fracture_settings.indentation),
                   0.5 * fragment_half_length(0.05, defaults.fracture_settings.indentation));
}

TEST(CanonicalJson, OneSpellingPerScene) {
  const std::string a = canonical_json(resolved(R"({"wire": {"speed_m_per_s": 10}, "seed": 1})"));
  const std::string b = canonical_json(resolved(R"({"seed": 1, "wire": {"speed_m_per_s": 10.0}})"));
  const std::string c = canonical_json(resolved(R"({"wire": {"speed_m_per_s": 1e1}})"));
  const std::string d = canonical_json(resolved("{}"));  // the default is 10 m/s, seed 1
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
  EXPECT_EQ(a, d);
  // -0 is 0; keys are sorted (grains before seed before wire).
  EXPECT_EQ(canonical_json(resolved(R"({"numerics": {"time_step_s": -0.0}})")), d);
  EXPECT_LT(d.find("\"grains\""), d.find("\"seed\""));
  EXPECT_LT(d.find("\"seed\""), d.find("\"wire\""));
}

TEST(CanonicalJson, PhysicsFieldsChangeItOutputFieldsDoNot) {
  const kerf::v1::Scene base = resolved("{}");
  const std::string key = canonical_json(base, CanonicalPart::kPhysicsOnly);
  for (const char* set : {"seed=2", "wire.speed_m_per_s=11", "grains.count=41", "fracture.critical_force_n=0.031",
                          "slurry.enabled=false", "numerics.integrator=gear5"}) {
    kerf::v1::Scene s = base;
    apply_override(s, set);
    EXPECT_NE(canonical_json(s, CanonicalPart::kPhysicsOnly), key) << set;
  }
  kerf::v1::Scene s = base;
  apply_override(s, "output.snapshot_interval_s=0.5");
  EXPECT_EQ(canonical_json(s, CanonicalPart::kPhysicsOnly), key);
  EXPECT_NE(canonical_json(s), canonical_json(base));
}

}  // namespace
}  // namespace kerf
