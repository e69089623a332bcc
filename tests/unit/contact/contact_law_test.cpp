// The contact law (docs/model.md section 2, Eq. 1-2) on real overlaps of convex polygons:
// closed-form flat contacts, damping and its clamp, the tangential history and Coulomb cap,
// and the conservation and invariance properties any correct force law must have.
#include "contact/contact_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <vector>

#include "geometry/overlap.h"
#include "kerf/geometry/polygon.h"

namespace kerf {
namespace {

ConvexPolygon polygon(std::initializer_list<Vec2> vertices) {
  const std::vector<Vec2> v(vertices);
  // trusted() does not check; make sure the test's own shapes are what they claim to be.
  EXPECT_EQ(convex_polygon_defect(v), "");
  return ConvexPolygon::trusted(v);
}

void expect_relative(double actual, double expected, double rel) {
  EXPECT_LE(std::abs(actual - expected), rel * std::abs(expected))
      << "actual " << actual << ", expected " << expected;
}

void expect_vec_near(Vec2 actual, Vec2 expected, double tol) {
  EXPECT_LE(norm(actual - expected), tol) << "actual (" << actual.x << ", " << actual.y
                                          << "), expected (" << expected.x << ", " << expected.y
                                          << ")";
}

// Hand-set pair constants of the order of a 12.8 um SiC grain on silicon (docs/model.md section
// 8), so that expected forces follow from the law alone, not from the pair rules.
PairParameters pair_constants(double contact_length_sum) {
  PairParameters p;
  p.normal_stiffness = 2.0e5;      // N/m
  p.tangential_stiffness = 8.0e4;  // N/m
  p.normal_damping = 5.0e-4;       // N s/m
  p.tangential_damping = 3.0e-4;   // N s/m
  p.friction = 0.5;
  p.contact_length_sum = contact_length_sum;
  p.clamp_tensile_normal_force = true;
  return p;
}

// ---- a square resting on a wide block ----------------------------------------------------
//
// a: the block [-W, W] x [-H, 0]; b: a square of side L whose bottom face is a depth delta
// below the block's top, centred at x0. The overlap is the rectangle L x delta, the contact
// line the block's top face, the normal +y (from a to b), the tangent perp(+y) = -x.
struct FlatContact {
  static constexpr double W = 50e-6, H = 20e-6, L = 10e-6, x0 = 7e-6;
  double delta;

  ConvexPolygon block() const { return polygon({{-W, -H}, {W, -H}, {W, 0.0}, {-W, 0.0}}); }
  ConvexPolygon square() const {
    return polygon({{x0 - L / 2, -delta}, {x0 + L / 2, -delta}, {x0 + L / 2, L - delta},
                    {x0 - L / 2, L - delta}});
  }
  Vec2 block_center() const { return {0.0, -H / 2}; }
  Vec2 square_center() const { return {x0, L / 2 - delta}; }
  // a_i: the mean distance from the centroid to the vertices, for these two rectangles.
  double contact_length_sum() const {
    return std::hypot(W, H / 2) + L / std::sqrt(2.0);
  }
  // Lever arm from the square's centre down to the overlap centroid (x0, -delta/2).
  double square_lever() const { return L / 2 - delta / 2; }

  Overlap overlap() const {
    return compute_overlap(PlacedPolygon::from(block(), block_center()),
                           PlacedPolygon::from(square(), square_center()));
  }
  BodyMotion block_motion() const { return {block_center(), {}, 0.0}; }
  BodyMotion square_motion(Vec2 velocity = {}, double omega = 0.0) const {
    return {square_center(), velocity, omega};
  }
  // The elastic normal force of docs/model.md: k_n A0 / (a_i + a_j), A0 = L delta.
  double elastic_force(const PairParameters& p) const {
    return p.normal_stiffness * L * delta / contact_length_sum();
  }
};

constexpr double kDt = 1e-9;  // s

TEST(FlatContact, AreaAndNormalForceMatchTheClosedForm) {
  // 0.1 um of overlap (near F_crit) and 4e-11 m (static load): docs/model.md section 9.
  for (double delta : {1e-7, 4e-11}) {
    SCOPED_TRACE(delta);
    const FlatContact scene{delta};
    const Overlap o = scene.overlap();
    ASSERT_TRUE(o.overlapping());
    expect_relative(o.area, FlatContact::L * delta, 1e-12);
    expect_vec_near(o.normal, {0.0, 1.0}, 1e-12);  // from the block (a) up into the square (b)
    expect_vec_near(o.tangent, {-1.0, 0.0}, 1e-12);

    const PairParameters p = pair_constants(scene.contact_length_sum());
    ContactHistory history;
    const ContactForce f = evaluate_contact(o, p, scene.block_motion(), scene.square_motion(),
                                            kDt, history);
    const double fn = scene.elastic_force(p);
    expect_relative(f.normal_force, fn, 1e-12);
    expect_relative(f.normal_elastic, fn, 1e-12);
    // Repulsive: the square is pushed up, along +normal; at rest there is no tangential part.
    EXPECT_GT(f.force_on_b.y, 0.0);
    expect_vec_near(f.force_on_b, {0.0, fn}, 1e-12 * fn);
    EXPECT_EQ(f.tangential_force, 0.0);
    EXPECT_FALSE(f.sliding);
    // The force acts at c_O = (x0, -delta/2), right below the square's centre: no torque on
    // it; on the block, whose centre is x0 to the left, the downward push turns it clockwise.
    EXPECT_LE(std::abs(f.torque_on_b), 1e-12 * fn * FlatContact::L);
    expect_relative(f.torque_on_a, -FlatContact::x0 * fn, 1e-12);
  }
}

TEST(FlatContact, ElasticForceIsLinearInDepth) {
  // A0 / (a_i + a_j) is a penetration length: twice as deep, twice the force.
  const FlatContact shallow{2e-8}, deep{4e-8};
  const PairParameters p = pair_constants(shallow.contact_length_sum());
  ContactHistory h1, h2;
  const ContactForce f1 = evaluate_contact(shallow.overlap(), p, shallow.block_motion(),
                                           shallow.square_motion(), kDt, h1);
  const ContactForce f2 =
      evaluate_contact(deep.overlap(), p, deep.block_motion(), deep.square_motion(), kDt, h2);
  expect_relative(f2.normal_force, 2.0 * f1.normal_force, 1e-12);
}

// ---- normal damping ----------------------------------------------------------------------

TEST(NormalDamping, ApproachAddsTheDashpotForce) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double v = 0.5;  // m/s, the square moving down into the block
  ContactHistory history;
  const ContactForce f = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({0.0, -v}), kDt, history);
  expect_relative(f.approach_speed, v, 1e-12);
  expect_relative(f.normal_force, scene.elastic_force(p) + p.normal_damping * v, 1e-12);

  // Only the relative motion counts: the block rising at v is the same approach.
  BodyMotion rising = scene.block_motion();
  rising.velocity = {0.0, v};
  ContactHistory history2;
  const ContactForce g = evaluate_contact(o, p, rising, scene.square_motion(), kDt, history2);
  expect_relative(g.normal_force, f.normal_force, 1e-12);
}

TEST(NormalDamping, FastSeparationIsClampedToZeroNotPulled) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  PairParameters p = pair_constants(scene.contact_length_sum());
  const double elastic = scene.elastic_force(p);
  // Separating so fast that the dashpot outweighs the spring ten times over.
  const double v = 10.0 * elastic / p.normal_damping;
  const BodyMotion leaving = scene.square_motion({0.0, v});

  ContactHistory history;
  const ContactForce clamped =
      evaluate_contact(o, p, scene.block_motion(), leaving, kDt, history);
  EXPECT_EQ(clamped.normal_force, 0.0);
  EXPECT_EQ(clamped.force_on_b.x, 0.0);
  EXPECT_EQ(clamped.force_on_b.y, 0.0);
  expect_relative(clamped.approach_speed, -v, 1e-12);

  // Unclamped, the dashpot pulls the bodies together: Fn = elastic - b_n v = -9 elastic.
  p.clamp_tensile_normal_force = false;
  ContactHistory history2;
  const ContactForce pulled = evaluate_contact(o, p, scene.block_motion(), leaving, kDt, history2);
  expect_relative(pulled.normal_force, -9.0 * elastic, 1e-12);
  EXPECT_LT(pulled.force_on_b.y, 0.0);
}

// ---- tangential spring, dashpot and Coulomb cap ------------------------------------------

TEST(Tangential, StickingSpringAccumulatesTheSlidingDisplacement) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double fn = scene.elastic_force(p);
  ContactHistory history;
  double s = 0.0;  // expected history: the integral of vt dt
  for (int step = 1; step <= 5; ++step) {
    SCOPED_TRACE(step);
    const double u = 0.01 * step;  // m/s, the square sliding to +x, slowly speeding up
    const double vt = -u;          // along e_t = -x
    s += vt * kDt;
    const ContactForce f = evaluate_contact(o, p, scene.block_motion(),
                                            scene.square_motion({u, 0.0}), kDt, history);
    const double ft = -(p.tangential_stiffness * s + p.tangential_damping * vt);
    ASSERT_LT(std::abs(ft), p.friction * fn);  // the test's premise: below the cap
    EXPECT_FALSE(f.sliding);
    expect_relative(f.sliding_velocity, vt, 1e-12);
    expect_relative(history.tangential_displacement, s, 1e-12);
    // Spring and dashpot nearly cancel here, so compare relative to the terms, not the sum.
    const double terms = std::abs(p.tangential_stiffness * s) + std::abs(p.tangential_damping * vt);
    EXPECT_NEAR(f.tangential_force, ft, 1e-12 * terms);
    // Friction on the square points against its motion (-x), and the normal force is intact.
    EXPECT_LT(f.force_on_b.x, 0.0);
    expect_vec_near(f.force_on_b, {-ft, fn}, 1e-12 * fn);
    // Applied at c_O below the square's centre, the backward push turns it clockwise.
    // The centroid's x is exact only to rounding (~1e-14 of the square's size for this
    // 1000:1 sliver of overlap), and that offset times the large normal force enters the
    // torque too.
    EXPECT_NEAR(f.torque_on_b, scene.square_lever() * (-ft),
                1e-12 * std::abs(scene.square_lever() * ft) + 1e-14 * FlatContact::L * fn);
  }
}

TEST(Tangential, CoulombCapBindsAndResetsTheSpring) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double fn = scene.elastic_force(p);
  const double cap = p.friction * fn;
  // A stored displacement (s > 0: the square displaced along e_t = -x) whose spring force
  // alone is ten times the cap. The square keeps sliding that way, slowly (vt = -u > 0), so
  // that the dashpot alone is far below the cap.
  ContactHistory history{10.0 * cap / p.tangential_stiffness};
  const double u = -1e-3;  // m/s, the square's x-velocity
  const ContactForce f = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({u, 0.0}), kDt, history);
  EXPECT_TRUE(f.sliding);
  expect_relative(std::abs(f.tangential_force), cap, 1e-12);
  EXPECT_LT(f.tangential_force, 0.0);  // against the stored displacement (s > 0)
  // Cundall-Strack: the spring alone now holds exactly what friction holds.
  expect_relative(p.tangential_stiffness * history.tangential_displacement, -f.tangential_force, 1e-12);
  // The normal force is unaffected, and |Ft| / Fn is the friction coefficient.
  expect_relative(f.normal_force, fn, 1e-12);
  expect_relative(std::abs(f.force_on_b.x) / f.force_on_b.y, p.friction, 1e-12);

  // Continued sliding the same way stays on the cap: the reset left no excess in the spring.
  const ContactForce g = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({u, 0.0}), kDt, history);
  EXPECT_TRUE(g.sliding);
  expect_relative(std::abs(g.tangential_force), cap, 1e-12);

  // Reversing the motion unloads the spring at once (elastic unloading, Cundall-Strack): the
  // contact sticks again, below the cap, with the spring where the reset left it.
  const double s_before = history.tangential_displacement;
  const ContactForce r = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({-u, 0.0}), kDt, history);
  EXPECT_FALSE(r.sliding);
  EXPECT_LT(std::abs(r.tangential_force), cap);
  expect_relative(history.tangential_displacement, s_before + u * kDt, 1e-12);  // vt = u now
}

TEST(Tangential, NoNormalForceMeansNoFriction) {
  // With Fn clamped to zero the Coulomb cap is zero: a separating contact cannot drag.
  const FlatContact scene{1e-8};
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double v = 10.0 * scene.elastic_force(p) / p.normal_damping;
  ContactHistory history{1e-10};
  const ContactForce f = evaluate_contact(scene.overlap(), p, scene.block_motion(),
                                          scene.square_motion({0.3, v}), kDt, history);
  EXPECT_EQ(f.normal_force, 0.0);
  EXPECT_EQ(f.tangential_force, 0.0);
  EXPECT_TRUE(f.sliding);
}

// ---- rotation: velocity at the contact point is v + omega x r ----------------------------

TEST(Spin, SpinningSquareSlidesAtOmegaTimesLever) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double omega = 1e5;  // rad/s, counter-clockwise: the square's bottom moves to +x
  ContactHistory history;
  const ContactForce f = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({}, omega), kDt, history);
  // Bottom moving at omega * lever along +x, i.e. along -e_t; no normal component.
  expect_relative(f.sliding_velocity, -omega * scene.square_lever(), 1e-12);
  EXPECT_LE(std::abs(f.approach_speed), 1e-12 * omega * scene.square_lever());
}

TEST(Spin, RollingWithoutSlipHasNoSlidingVelocity) {
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double omega = -2e5;  // clockwise ...
  const double v = -omega * scene.square_lever();  // ... while moving to +x: rolling
  ContactHistory history;
  const ContactForce f = evaluate_contact(o, p, scene.block_motion(),
                                          scene.square_motion({v, 0.0}, omega), kDt, history);
  EXPECT_LE(std::abs(f.sliding_velocity), 1e-12 * v);
  EXPECT_LE(std::abs(f.tangential_force), 1e-12 * p.tangential_damping * v);
}

TEST(Spin, TurningBlockLiftsItsFaceIntoTheSquare) {
  // The block turning counter-clockwise about its centre raises its top face at x0 > 0 at
  // omega * x0: an approach speed, though neither centre moves.
  const FlatContact scene{1e-8};
  const Overlap o = scene.overlap();
  const PairParameters p = pair_constants(scene.contact_length_sum());
  const double omega = 3e4;
  BodyMotion turning = scene.block_motion();
  turning.angular_velocity = omega;
  ContactHistory history;
  const ContactForce f = evaluate_contact(o, p, turning, scene.square_motion(), kDt, history);
  expect_relative(f.approach_speed, omega * FlatContact::x0, 1e-12);
  // The face also moves sideways, at omega * (H/2 - delta/2) towards -x (along +e_t), so the
  // resting square slides along -e_t relative to it.
  expect_relative(f.sliding_velocity, -omega * (FlatContact::H / 2 - scene.delta / 2), 1e-12);
}

// ---- an oblique contact: conservation, invariance, symmetry ------------------------------
//
// Two irregular polygons, each rotated, placed off the origin, the corner of one pressed into
// the other, both moving and spinning, with some tangential history.
struct ObliqueContact {
  ConvexPolygon a, b;
  BodyMotion ma, mb;
  double history = 0.0;

  static ObliqueContact make(const RigidTransform& frame) {
    const double um = 1e-6;
    const ConvexPolygon a_local = polygon(
        {{-4 * um, -3 * um}, {3 * um, -4 * um}, {5 * um, 1 * um}, {1 * um, 4 * um}, {-3 * um, 2 * um}});
    const ConvexPolygon b_local = polygon(
        {{-2 * um, -2 * um}, {2 * um, -3 * um}, {3 * um, 1 * um}, {0.0, 3 * um}, {-3 * um, 1 * um}});
    // Placement in the reference frame, then the whole scene moved by `frame`.
    const RigidTransform place_a = RigidTransform::from(0.4, {1.0 * um, -0.5 * um});
    const RigidTransform place_b = RigidTransform::from(1.1, {5.5 * um, 4.0 * um});
    ObliqueContact s;
    s.a = a_local.transformed(place_a).transformed(frame);
    s.b = b_local.transformed(place_b).transformed(frame);
    const Rotation r = frame.rotation;
    s.ma = {frame.apply(place_a.apply(centroid(a_local.vertices()))), r.apply({0.3, -0.2}), 2e5};
    s.mb = {frame.apply(place_b.apply(centroid(b_local.vertices()))), r.apply({-0.5, 0.1}), -3e5};
    s.history = 1e-7;  // its spring force, k_t s, is ~15 % of the normal force
    return s;
  }

  Overlap overlap() const {
    return compute_overlap(PlacedPolygon::from(a, ma.center), PlacedPolygon::from(b, mb.center));
  }
  ContactForce force(const PairParameters& p) const {
    ContactHistory h{history};
    return evaluate_contact(overlap(), p, ma, mb, kDt, h);
  }
};

PairParameters oblique_pair() {
  PairParameters p = pair_constants(8e-6);
  p.friction = 2.0;  // high, so that the spring-dashpot branch (no cap) is exercised too
  return p;
}

TEST(ObliqueContact, ConfigurationIsAGenuineTwoCrossingContact) {
  // Premise of the tests below, checked so that they cannot pass on a degenerate scene.
  const ObliqueContact s = ObliqueContact::make({});
  const Overlap o = s.overlap();
  ASSERT_TRUE(o.overlapping());
  EXPECT_EQ(o.normal_source, NormalSource::kCrossingChord);
  EXPECT_GT(dot(o.normal, s.mb.center - s.ma.center), 0.0);  // from a to b
  const ContactForce f = s.force(oblique_pair());
  EXPECT_GT(f.normal_force, 0.0);
  EXPECT_NE(f.tangential_force, 0.0);
  EXPECT_NE(f.torque_on_a, 0.0);
  EXPECT_NE(f.torque_on_b, 0.0);
  // The two friction values used below pick the two branches of the tangential law.
  EXPECT_FALSE(f.sliding);
  PairParameters slippery = oblique_pair();
  slippery.friction = 0.05;
  EXPECT_TRUE(s.force(slippery).sliding);
}

TEST(ObliqueContact, TotalAngularMomentumIsConserved) {
  // Forces -F on a and F on b, with the torques about each centre: the total torque about
  // any point (here the origin) must vanish, i.e. both forces act on one line of action.
  for (double friction : {2.0, 0.05}) {  // sticking and capped
    SCOPED_TRACE(friction);
    PairParameters p = oblique_pair();
    p.friction = friction;
    for (const RigidTransform& frame :
         {RigidTransform{}, RigidTransform::from(-0.9, {30e-6, 12e-6})}) {
      const ObliqueContact s = ObliqueContact::make(frame);
      const ContactForce f = s.force(p);
      const Vec2 F = f.force_on_b;
      const double total = f.torque_on_a + f.torque_on_b + cross(s.ma.center, -F) +
                           cross(s.mb.center, F);
      const double scale =
          norm(F) * std::max({norm(s.ma.center), norm(s.mb.center), 5e-6});
      EXPECT_LE(std::abs(total), 1e-12 * scale) << "total torque " << total;
    }
  }
}

TEST(ObliqueContact, ForcesAreInvariantUnderARigidMotionOfTheScene) {
  for (double friction : {2.0, 0.05}) {
    SCOPED_TRACE(friction);
    PairParameters p = oblique_pair();
    p.friction = friction;
    const ObliqueContact ref = ObliqueContact::make({});
    const RigidTransform frame = RigidTransform::from(2.3, {40e-6, -25e-6});
    const ObliqueContact moved = ObliqueContact::make(frame);
    const Overlap o1 = ref.overlap(), o2 = moved.overlap();
    const ContactForce f1 = ref.force(p), f2 = moved.force(p);
    const double F = norm(f1.force_on_b);

    expect_relative(o2.area, o1.area, 1e-12);
    expect_relative(std::abs(f2.normal_force), std::abs(f1.normal_force), 1e-12);
    expect_relative(std::abs(f2.tangential_force), std::abs(f1.tangential_force), 1e-12);
    expect_relative(norm(f2.force_on_b), F, 1e-12);
    // Stronger: the force turns with the scene, and torques (scalars in 2D) do not change.
    expect_vec_near(f2.force_on_b, frame.rotation.apply(f1.force_on_b), 1e-12 * F);
    EXPECT_NEAR(f2.torque_on_a, f1.torque_on_a, 1e-12 * F * 5e-6);
    EXPECT_NEAR(f2.torque_on_b, f1.torque_on_b, 1e-12 * F * 5e-6);
    EXPECT_EQ(f2.sliding, f1.sliding);
  }
}

TEST(ObliqueContact, CommonDriftDoesNotChangeTheForce) {
  // Galilean invariance: only relative velocities enter the law.
  const PairParameters p = oblique_pair();
  const ObliqueContact ref = ObliqueContact::make({});
  ObliqueContact drifting = ref;
  drifting.ma.velocity += Vec2{12.0, -7.0};  // wire speeds, m/s
  drifting.mb.velocity += Vec2{12.0, -7.0};
  const ContactForce f1 = ref.force(p), f2 = drifting.force(p);
  const double F = norm(f1.force_on_b);
  expect_vec_near(f2.force_on_b, f1.force_on_b, 1e-12 * F);
}

TEST(ObliqueContact, SwappingTheBodiesGivesEachTheSameForce) {
  for (double friction : {2.0, 0.05}) {
    SCOPED_TRACE(friction);
    PairParameters p = oblique_pair();
    p.friction = friction;
    const ObliqueContact s = ObliqueContact::make(RigidTransform::from(0.3, {2e-6, 1e-6}));
    const ContactForce ab = s.force(p);

    // Same scene with the roles exchanged. The history is the displacement of b relative to a
    // along e_t; both flip under the swap, so the stored number is unchanged.
    ContactHistory h{s.history};
    const Overlap ba_overlap = compute_overlap(PlacedPolygon::from(s.b, s.mb.center),
                                               PlacedPolygon::from(s.a, s.ma.center));
    const ContactForce ba = evaluate_contact(ba_overlap, p, s.mb, s.ma, kDt, h);

    const double F = norm(ab.force_on_b);
    // The force on the original a is -ab.force_on_b; it is now "the force on b".
    expect_vec_near(ba.force_on_b, -ab.force_on_b, 1e-12 * F);
    EXPECT_NEAR(ba.torque_on_b, ab.torque_on_a, 1e-12 * F * 5e-6);
    EXPECT_NEAR(ba.torque_on_a, ab.torque_on_b, 1e-12 * F * 5e-6);
    expect_relative(ba.normal_force, ab.normal_force, 1e-12);
  }
}

}  // namespace
}  // namespace kerf
