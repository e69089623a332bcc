// `kerf-sim contact`: a small built-in scene of polygon pairs, with the overlap the geometry
// kernel finds and the force the contact law gives. A quick look at the kernel at work.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "contact/contact_law.h"
#include "contact/material.h"
#include "geometry/overlap.h"

namespace kerf::cli {

namespace {

ConvexPolygon box(double half_width, double half_height) {
  const Vec2 v[] = {{-half_width, -half_height}, {half_width, -half_height},
                    {half_width, half_height}, {-half_width, half_height}};
  return ConvexPolygon::trusted(v);
}

struct DemoPair {
  std::string name;
  ConvexPolygon grain;  // in the grain's frame, centroid at the origin
  ConvexPolygon block;  // the surface block, centred at `block_center` in the grain's frame
  Vec2 block_center;
  Vec2 grain_velocity;
};

}  // namespace

int run_contact_demo(int /*argc*/, char** /*argv*/) {
  const Material sic = *find_builtin_material("SiC");
  const Material si = *find_builtin_material("Si");
  const double d = 12.8e-6;  // an F500 grain: ds50
  const double r = 0.5 * d;
  const double apothem = r * std::cos(std::numbers::pi / 6);

  std::vector<DemoPair> pairs;
  // A hexagon resting with its flat bottom face 0.1 um into the block.
  pairs.push_back({"flat face, 0.1 um deep", regular_polygon(6, r),
                   box(25e-6, 10e-6), {0.0, -apothem - 10e-6 + 0.1e-6}, {0.0, -1.0}});
  // The same hexagon turned to press a corner in, sliding at 10 m/s.
  pairs.push_back({"corner, 0.1 um deep, sliding", regular_polygon(6, r, {}, std::numbers::pi / 2),
                   box(25e-6, 10e-6), {0.0, -r - 10e-6 + 0.1e-6}, {10.0, 0.0}});

  ContactRules rules;
  std::printf("%-30s %12s %12s %12s %12s %12s %12s\n", "pair", "A0 [um^2]", "depth [nm]",
              "n_y", "Fn [N]", "Ft [N]", "torque [N m]");
  for (const DemoPair& p : pairs) {
    const PlacedPolygon grain = PlacedPolygon::from(p.grain, {0.0, 0.0});
    const PlacedPolygon block = PlacedPolygon::from(p.block.translated(p.block_center),
                                                    p.block_center);
    const Overlap o = compute_overlap(grain, block);
    const PolygonProperties g = polygon_properties(p.grain.vertices());
    const ContactSide grain_side{&sic, d, sic.density * g.area * d, g.mean_vertex_distance};
    const ContactSide block_side{&si, d, INFINITY,
                                 polygon_properties(p.block.vertices()).mean_vertex_distance};
    const PairParameters pair = make_pair_parameters(grain_side, block_side, rules);
    ContactHistory history;
    const ContactForce f = evaluate_contact(o, pair, {{0.0, 0.0}, p.grain_velocity, 0.0},
                                            {p.block_center, {0.0, 0.0}, 0.0}, 1e-10, history);
    std::printf("%-30s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", p.name.c_str(),
                o.area * 1e12, 1e9 * o.area / pair.contact_length_sum, o.normal.y,
                -f.force_on_b.y, f.tangential_force, f.torque_on_a);
  }
  return 0;
}

}  // namespace kerf::cli
