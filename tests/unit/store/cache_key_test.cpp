// The result-cache key: one key per physics, whatever the scene file looked like; a new key
// for any change of physics or of the model version; the same key when only the output
// cadence changes (docs/service.md, "The cache").
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "kerf/spec/canonical_json.h"
#include "kerf/spec/scene_defaults.h"
#include "kerf/spec/scene_file.h"
#include "store/cache_key.h"
#include "store/sha256.h"

namespace kerf::store {
namespace {

constexpr const char* kVersion = "kerf-model-test-1";

std::string key_of_json(const std::string& json) {
  return cache_key(resolve_defaults(parse_scene_json(json, "test")), kVersion);
}

kerf::v1::Scene reference() { return resolve_defaults(load_scene_file(std::string(KERF_SCENES_DIR) + "/reference.json")); }

std::string key_with(const std::vector<std::string>& overrides) {
  kerf::v1::Scene s = load_scene_file(std::string(KERF_SCENES_DIR) + "/reference.json");
  for (const std::string& o : overrides) apply_override(s, o);
  return cache_key(resolve_defaults(s), kVersion);
}

TEST(StoreCacheKey, IsTheDigestOfVersionNewlineAndCanonicalPhysics) {
  // The physics-only text of the resolved reference scene, written out: if the canonical
  // encoding changes, every stored key changes with it, and this test says so.
  const std::string expected_text =
      std::string(kVersion) + "\n" +
      R"({"contact":{"clamp_tensile_normal_force":true,"damping_sizing":"contact_stiffness","friction_rule":"minimum",)"
      R"("normal_restitution":0.5,"stiffness_rule":"series","stiffness_size_fraction":0.5,"surface_law":"plastic"},)"
      R"("fracture":{"crack_length_coefficient_um":13.75,"crack_length_exponent":0.85,"critical_force_n":0.03,)"
      R"("enabled":true,"event_force":"elastic","event_hysteresis":0.01,"event_rule":"grain","indenter_half_angle_deg":45,)"
      R"("lateral_length_meaning":"half_length","median_crack_factor":0.14285714285714285,)"
      R"("plastic_zone_factor":2.65,"vickers_factor":2},)"
      R"("grains":{"count":40,"grit":"F500","lloyd_iterations":2,"material":"SiC","max_size_um":32.5,"min_size_um":2.5,)"
      R"("size_distribution":"truncated_lognormal"},)"
      R"("numerics":{"integrator":"velocity_verlet","steps_per_collision":50,"time_step_s":0},)"
      R"("run":{"rate_estimator":"event_log","sim_time_s":1e-04,"target_rel_error":0,"wall_time_limit_s":0,"warmup":"wire_settled",)"
      R"("warmup_s":0},"seed":1,)"
      R"("slurry":{"density_kg_per_m3":1120,"drag_coefficient":1.1,"drag_law":"flat_plate","enabled":true,)"
      R"("slip_includes_rotation":true,"viscosity_pa_s":0.06},)"
      R"("surface":{"block_height_um":25,"block_length_um":25,"material":"Si","piece_capacity":1280},)"
      R"("window":{"length_um":500},)"
      R"("wire":{"material":"steel","pressure_pa":1e+05,"slice_depth_um":0,"speed_m_per_s":10,"thickness_um":120}})";
  EXPECT_EQ(cache_key(reference(), kVersion), sha256_hex(expected_text));
  EXPECT_EQ(cache_key(reference(), kVersion),
            sha256_hex(std::string(kVersion) + "\n" + canonical_json(reference(), CanonicalPart::kPhysicsOnly)));
}

TEST(StoreCacheKey, Is64LowercaseHexDigits) {
  const std::string key = cache_key(reference(), kVersion);
  ASSERT_EQ(key.size(), 64u);
  for (char c : key) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << key;
}

TEST(StoreCacheKey, NumberSpellingsAgree) {
  const std::string ten = key_of_json(R"({"wire": {"speed_m_per_s": 10}})");
  EXPECT_EQ(key_of_json(R"({"wire": {"speed_m_per_s": 10.0}})"), ten);
  EXPECT_EQ(key_of_json(R"({"wire": {"speed_m_per_s": 1e1}})"), ten);
  EXPECT_EQ(key_of_json(R"({"wire": {"speed_m_per_s": 100e-1}})"), ten);
  EXPECT_EQ(key_of_json(R"({"wire": {"pressure_pa": 100000}})"), key_of_json(R"({"wire": {"pressure_pa": 1.0e5}})"));
  EXPECT_NE(key_of_json(R"({"wire": {"speed_m_per_s": 10.000001}})"), ten);
}

TEST(StoreCacheKey, NegativeZeroIsZero) {
  const std::string zero = key_of_json(R"({"wire": {"slice_depth_um": 0}})");
  EXPECT_EQ(key_of_json(R"({"wire": {"slice_depth_um": -0.0}})"), zero);
  EXPECT_EQ(key_with({"wire.slice_depth_um=-0"}), zero);
  EXPECT_EQ(key_with({"numerics.time_step_s=-0.0"}), key_with({"numerics.time_step_s=0"}));
}

TEST(StoreCacheKey, KeyOrderDoesNotMatter) {
  EXPECT_EQ(key_of_json(R"({"seed": 3, "wire": {"speed_m_per_s": 12, "pressure_pa": 2e5}, "grains": {"count": 30}})"),
            key_of_json(R"({"grains": {"count": 30}, "wire": {"pressure_pa": 2e5, "speed_m_per_s": 12}, "seed": 3})"));
}

TEST(StoreCacheKey, DefaultsWrittenOutOrLeftOutAgree) {
  // The reference file leaves most fields out; its resolved text, read back as a scene file,
  // writes every one of them out.
  const kerf::v1::Scene resolved = reference();
  const kerf::v1::Scene spelled_out = parse_scene_json(canonical_json(resolved), "every default");
  EXPECT_EQ(cache_key(resolve_defaults(spelled_out), kVersion), cache_key(resolved, kVersion));
  // And the empty scene is the defaults: the reference file only states them.
  EXPECT_EQ(key_of_json("{}"), cache_key(resolved, kVersion));
}

TEST(StoreCacheKey, EveryPhysicsFieldChangesIt) {
  const std::vector<std::string> changes = {
      "seed=2",
      "window.length_um=400",
      "grains.count=30",
      "grains.grit=F600",
      "grains.lloyd_iterations=3",
      "wire.speed_m_per_s=20",
      "wire.pressure_pa=2e5",
      "wire.slice_depth_um=10",
      "wire.thickness_um=100",
      "surface.block_length_um=20",
      "surface.piece_capacity=400",
      "slurry.enabled=false",
      "slurry.viscosity_pa_s=0.1",
      "fracture.enabled=false",
      "fracture.critical_force_n=0.05",
      "fracture.median_crack_factor=0.2",
      "fracture.lateral_length_meaning=full_length",
      "fracture.event_hysteresis=0.05",
      "fracture.event_rule=first_peak",
      "fracture.event_force=total",
      "contact.normal_restitution=0.4",
      "contact.friction_rule=arithmetic_mean",
      "contact.damping_sizing=normal_stiffness",
      "contact.surface_law=area",
      "grains.size_distribution=lognormal",
      "grains.min_size_um=3",
      "slurry.drag_law=schiller_naumann",
      "run.warmup=fixed",
      "numerics.integrator=gear5",
      "numerics.time_step_s=1e-9",
      "run.sim_time_s=2e-4",
      "run.target_rel_error=0.05",
  };
  std::set<std::string> keys = {key_with({})};
  for (const std::string& change : changes) {
    EXPECT_TRUE(keys.insert(key_with({change})).second) << change << " did not change the key";
  }
  EXPECT_EQ(keys.size(), changes.size() + 1);
}

TEST(StoreCacheKey, OutputCadenceDoesNotChangeIt) {
  const std::string base = key_with({});
  EXPECT_EQ(key_with({"output.snapshot_interval_s=1e-6"}), base);
  EXPECT_EQ(key_with({"output.progress_interval_s=5"}), base);
  EXPECT_EQ(key_with({"output.snapshot_interval_s=2e-8", "output.progress_interval_s=0.1"}), base);
}

// The step's thread count changes no bit of a result (tests/unit/world/step_threads_test.cpp):
// a run on 2 threads answers for one on 1.
TEST(StoreCacheKey, ThreadsOfTheStepDoNotChangeIt) {
  const std::string base = key_with({});
  EXPECT_EQ(key_with({"numerics.threads=2"}), base);
  EXPECT_EQ(key_with({"numerics.threads=0"}), base);
  EXPECT_NE(key_with({"numerics.threads=2", "numerics.steps_per_collision=60"}), base);
}

TEST(StoreCacheKey, ModelVersionChangesIt) {
  const kerf::v1::Scene s = reference();
  EXPECT_NE(cache_key(s, "kerf-model-test-1"), cache_key(s, "kerf-model-test-2"));
  EXPECT_NE(cache_key(s, ""), cache_key(s, "kerf-model-test-1"));
  EXPECT_EQ(cache_key(s, "kerf-model-test-1"), cache_key(reference(), "kerf-model-test-1"));
}

}  // namespace
}  // namespace kerf::store
