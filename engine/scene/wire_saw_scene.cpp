#include "scene/wire_saw_scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "physics/fluid/slurry_module.h"
#include "scene/grain_shapes.h"

namespace kerf {

namespace {

double circumradius(const ConvexPolygon& p) {
  double r = 0.0;
  for (Vec2 v : p) r = std::max(r, norm(v));
  return r;
}

}  // namespace

WireSawScene build_wire_saw_scene(const WireSawSpec& spec) {
  if (spec.grain_material == nullptr || spec.wire_material == nullptr || spec.surface_material == nullptr) {
    throw std::invalid_argument("wire-saw scene: grain, wire and surface materials are required");
  }
  WireSawScene scene;
  const double length = spec.window_length;
  scene.options = spec.world;
  scene.options.window = {0.0, length};
  scene.slice_depth = spec.slice_depth > 0.0 ? spec.slice_depth : std::exp(spec.grain_sizes.mu) * 1e-6;
  const double depth = scene.slice_depth;

  // The surface: blocks tiling the window exactly, tops at y = 0.
  const int blocks = std::max(1, static_cast<int>(std::lround(length / spec.block_length)));
  const double block = length / blocks;
  scene.first_surface = static_cast<int>(scene.bodies.size());
  for (int k = 0; k < blocks; ++k) {
    BodySpec b;
    b.name = "surface " + std::to_string(k);
    b.kind = BodyKind::kFixed;
    b.shape = rectangle({k * block, -spec.block_height}, {(k + 1) * block, 0.0});
    b.material = spec.surface_material;
    b.depth = depth;
    b.contact_length_rule = ContactLengthRule::kPartner;  // a wall: the grain's a_i
    scene.bodies.push_back(b);
  }
  scene.surface_blocks = blocks;
  scene.block_height = spec.block_height;
  // Spare slots for the pieces fracture will cut: inactive until used.
  const int slots = spec.fracture ? std::max(blocks, spec.surface_capacity) : blocks;
  for (int k = blocks; k < slots; ++k) {
    BodySpec spare = scene.bodies[scene.first_surface];
    spare.name = "surface piece " + std::to_string(k);
    spare.active = false;
    scene.bodies.push_back(spare);
  }
  scene.surface_count = slots;
  scene.surface_top = 0.0;

  // Grains: shapes of the drawn sizes, turned at random, placed above the surface so that their
  // circumcircles do not overlap (periodic in x), in a band sized for a loose packing.
  const Grains grains =
      grain_shapes(spec.grain_count, spec.grain_sizes, spec.seed, spec.lloyd_iterations, spec.grain_size_range);
  std::mt19937_64 rng(spec.seed ^ 0x9e3779b97f4a7c15ull);
  auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<double> radii;
  double circle_area = 0.0, largest = 0.0;
  for (const ConvexPolygon& g : grains.shapes) {
    radii.push_back(circumradius(g));
    circle_area += std::numbers::pi * radii.back() * radii.back();
    largest = std::max(largest, 2.0 * radii.back());
  }
  const double gap = 0.01 * largest;  // clearance above the surface and below the wire
  double band = std::max(circle_area / (0.3 * length), 1.5 * largest);
  std::vector<Vec2> placed;
  scene.first_grain = static_cast<int>(scene.bodies.size());
  for (size_t k = 0; k < grains.shapes.size(); ++k) {
    const double r = radii[k];
    Vec2 centre;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 2000 == 0) band *= 1.2;  // crowded: widen the band
      centre = {length * uniform(), gap + r + (band - 2 * r) * uniform()};
      bool free = true;
      for (size_t m = 0; m < placed.size() && free; ++m) {
        double dx = centre.x - placed[m].x;
        dx -= length * std::nearbyint(dx / length);
        const double dy = centre.y - placed[m].y;
        const double reach = r + radii[m] + gap;
        free = dx * dx + dy * dy > reach * reach;
      }
      if (free) break;
    }
    placed.push_back(centre);
    BodySpec g;
    g.name = "grain " + std::to_string(k);
    g.kind = BodyKind::kFree;
    g.shape = grains.shapes[k].transformed(RigidTransform::from(2 * std::numbers::pi * uniform(), centre));
    g.material = spec.grain_material;
    g.depth = grains.sizes_m[k];  // a prism of depth d_i (docs/model.md section 1)
    g.stiffness_size = grains.sizes_m[k];
    scene.bodies.push_back(g);
  }
  scene.grain_count = static_cast<int>(grains.shapes.size());
  double top = 0.0;
  for (size_t k = 0; k < placed.size(); ++k) top = std::max(top, placed[k].y + radii[k]);

  // The wire: a strip reaching a grain past each end of the window (its nearest image must
  // cover every grain), pressed down by p0 L D, its y-inertia a steel strip L x D x d_wire.
  BodySpec wire;
  wire.name = "wire";
  wire.kind = BodyKind::kLoadControlled;
  const double margin = 1.5 * largest;
  const double bottom = top + gap;
  wire.shape = rectangle({-margin, bottom}, {length + margin, bottom + spec.wire_thickness});
  wire.material = spec.wire_material;
  wire.depth = depth;
  wire.contact_length_rule = ContactLengthRule::kPartner;
  wire.velocity = {spec.wire_speed, 0.0};
  wire.load_axis = Axis::kY;
  scene.load = spec.pressure * length * depth;
  wire.load = -scene.load;
  wire.load_mass = spec.wire_material->density * length * depth * spec.wire_thickness;
  scene.wire = static_cast<int>(scene.bodies.size());
  scene.bodies.push_back(wire);

  if (spec.fracture) {
    auto module = std::make_unique<FractureModule>(spec.fracture_settings, scene.first_surface, scene.surface_count,
                                                   scene.options.window);
    scene.fracture = module.get();
    scene.observers.push_back(std::move(module));
  }
  if (spec.slurry) {
    scene.modules.push_back(std::make_unique<SlurryModule>(spec.slurry_properties, spec.fluid_model, scene.wire,
                                                           0.5 * spec.wire_thickness, scene.surface_top));
  }
  return scene;
}

}  // namespace kerf
