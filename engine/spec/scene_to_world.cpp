#include "spec/scene_to_world.h"

#include "contact/material.h"
#include "kerf/spec/scene_error.h"

namespace kerf {

namespace {

const Material* builtin(const std::string& name, const char* path) {
  try {
    return &builtin_material(name);
  } catch (const std::invalid_argument& e) {
    throw SceneError(path, std::string(path) + ": " + e.what());
  }
}

}  // namespace

WireSawSpec wire_saw_spec(const kerf::v1::Scene& s) {
  WireSawSpec w;
  w.seed = s.seed();
  w.window_length = s.window().length_um() * 1e-6;
  w.grain_count = static_cast<int>(s.grains().count());
  w.grain_sizes = s.grains().has_lognormal_mu()
                      ? lognormal_size(s.grains().lognormal_mu(), s.grains().lognormal_sigma())
                      : fit_lognormal(require_grit(s.grains().grit()).sizes);
  if (s.grains().size_distribution() == v1::Grains::SizeDistribution::truncated_lognormal) {
    w.grain_size_range = {s.grains().min_size_um(), s.grains().max_size_um()};
  }
  w.lloyd_iterations = static_cast<int>(s.grains().lloyd_iterations());
  w.grain_material = builtin(s.grains().material(), "grains.material");
  w.wire_speed = s.wire().speed_m_per_s();
  w.pressure = s.wire().pressure_pa();
  w.slice_depth = s.wire().slice_depth_um() * 1e-6;
  w.wire_thickness = s.wire().thickness_um() * 1e-6;
  w.wire_material = builtin(s.wire().material(), "wire.material");
  w.block_length = s.surface().block_length_um() * 1e-6;
  w.block_height = s.surface().block_height_um() * 1e-6;
  w.surface_material = builtin(s.surface().material(), "surface.material");
  w.surface_capacity = static_cast<int>(s.surface().piece_capacity());
  w.slurry = s.slurry().enabled();
  w.slurry_properties.viscosity = s.slurry().viscosity_pa_s();
  w.slurry_properties.density = s.slurry().density_kg_per_m3();
  w.slurry_properties.drag_coefficient = s.slurry().drag_coefficient();
  w.fluid_model.slip_rotation =
      s.slurry().slip_includes_rotation() ? SlipRotation::kRigidBody : SlipRotation::kIgnored;
  w.fluid_model.drag_law = s.slurry().drag_law() == v1::Slurry::DragLaw::schiller_naumann ? DragLaw::kSchillerNaumann : DragLaw::kFlatPlate;

  w.fracture = s.fracture().enabled();
  IndentationParameters& ind = w.fracture_settings.indentation;
  ind = indentation_parameters_for(*w.surface_material);
  ind.critical_force = s.fracture().critical_force_n();
  ind.beta_n_um = s.fracture().crack_length_coefficient_um();
  ind.n_n = s.fracture().crack_length_exponent();
  ind.beta_si = s.fracture().plastic_zone_factor();
  ind.psi_deg = s.fracture().indenter_half_angle_deg();
  ind.alpha = s.fracture().vickers_factor();
  ind.eps = s.fracture().median_crack_factor();
  ind.lc_meaning = s.fracture().lateral_length_meaning() == v1::Fracture::LateralLengthMeaning::full_length ? LateralLengthMeaning::kFullLength
                                                                          : LateralLengthMeaning::kHalfLength;
  const v1::Fracture::EventRule::Value rule = s.fracture().event_rule();
  w.fracture_settings.events = event_rule_parameters_for(
      ind, s.fracture().event_hysteresis(), rule == v1::Fracture::EventRule::first_peak ? EpisodeRefire::kNever : EpisodeRefire::kHigherPeaks);
  w.fracture_settings.scope = rule == v1::Fracture::EventRule::grain ? EventScope::kGrain : EventScope::kContact;
  w.fracture_settings.event_force = s.fracture().event_force() == v1::Fracture::EventForce::total ? EventForce::kTotal : EventForce::kElastic;

  ContactRules& c = w.world.contact;
  c.normal_restitution = s.contact().normal_restitution();
  c.stiffness_size_fraction = s.contact().stiffness_size_fraction();
  c.stiffness_rule = s.contact().stiffness_rule() == v1::Contact::StiffnessRule::arithmetic_mean ? PairStiffnessRule::kArithmeticMean
                                                                       : PairStiffnessRule::kSeries;
  c.friction_rule = s.contact().friction_rule() == v1::Contact::FrictionRule::arithmetic_mean ? PairFrictionRule::kArithmeticMean
                                                                     : PairFrictionRule::kMinimum;
  c.clamp_tensile_normal_force = s.contact().clamp_tensile_normal_force();
  c.damping_sizing = s.contact().damping_sizing() == v1::Contact::DampingSizing::normal_stiffness ? DampingSizing::kNormalStiffness
                                                                        : DampingSizing::kContactStiffness;
  c.surface_law = s.contact().surface_law() == v1::Contact::SurfaceLaw::area ? SurfaceLaw::kArea : SurfaceLaw::kPlastic;
  w.world.integrator = s.numerics().integrator() == v1::Numerics::Integrator::gear5 ? IntegratorKind::kGear5 : IntegratorKind::kVelocityVerlet;
  w.world.time_step = s.numerics().time_step_s();
  w.world.steps_per_collision = static_cast<int>(s.numerics().steps_per_collision());
  w.world.threads = static_cast<int>(s.numerics().threads());
  return w;
}

}  // namespace kerf
