// A rigid polygonal body as the world is given it, and the constants the world derives from it.
#pragma once

#include <string>

#include "contact/material.h"
#include "kerf/geometry/polygon.h"

namespace kerf {

// How a body moves (docs/model.md section 1: grains are free, the surface is fixed, the wire is
// pushed by a load along y while its x velocity is prescribed).
enum class BodyKind {
  kFree,            // x, y and phi follow Newton's laws
  kFixed,           // never moves
  kPrescribed,      // moves at its given constant velocity and spin, whatever the forces
  kLoadControlled,  // a constant force along `load_axis`, free along it; the other two
                    // degrees of freedom keep their given velocities (the wire)
};

enum class Axis { kX = 0, kY = 1 };

// Where a body's contact length a_i (docs/model.md section 2) comes from.
enum class ContactLengthRule {
  kOwn,      // `contact_length` if > 0, else the mean centroid-to-vertex distance (grains)
  kPartner,  // the partner grain's a_i: for walls (wire, surface), whose own size is arbitrary
};

struct BodySpec {
  std::string name;          // for messages ("grain 12", "wire")
  BodyKind kind = BodyKind::kFree;
  ConvexPolygon shape;       // vertices in the world frame at t = 0 (centroid anywhere)
  const Material* material = nullptr;
  // Out-of-plane depth, m: m = rho A depth, I = rho depth J (docs/model.md section 1; a grain of
  // size d has depth d).
  double depth = 0.0;
  // The size d that sets the contact stiffness k = Y d f (docs/model.md section 2); for walls
  // (wire, surface), 0: the partner grain's size is used instead. Two walls do not interact.
  double stiffness_size = 0.0;
  // a_i of docs/model.md section 2; 0 means the mean centroid-to-vertex distance of the shape.
  double contact_length = 0.0;
  ContactLengthRule contact_length_rule = ContactLengthRule::kOwn;
  Vec2 velocity;                  // initial (or prescribed) velocity of the centroid
  double angular_velocity = 0.0;  // initial (or prescribed) spin, rad/s
  // kLoadControlled: the axis the load acts along, the force (N, along +axis), and the mass
  // moving along it (0: rho A depth).
  Axis load_axis = Axis::kY;
  double load = 0.0;
  double load_mass = 0.0;
  // An inactive body takes no part in the run (a spare slot for surface pieces that fracture
  // will create; only fixed bodies may be inactive).
  bool active = true;
};

}  // namespace kerf
