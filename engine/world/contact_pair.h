// One entry of the pair list: two bodies that may touch, and the history of their contact.
#pragma once

#include <cstdint>

#include "contact/contact_law.h"
#include "geometry/overlap.h"

namespace kerf {

struct ContactPair {
  int32_t i = 0;  // i < j
  int32_t j = 0;
  PairParameters parameters;  // fixed for the pair: set when it enters the list
  // Kept while the contact lasts, reset when it ends.
  bool active = false;
  ContactHistory history;     // the tangential spring
  double stored_normal = 0.0;       // work done against the elastic normal force so far, J
  double stored_tangential = 0.0;   // 1/2 k_t s^2 after the last step, J
  double last_elastic_power = 0.0;  // elastic force x approach speed at the last step, W
  double last_area = 0.0;           // A0 at the last step, m^2
  // What the last step found, for reports (world frame, relative to body i's centroid).
  Vec2 last_point;
  Vec2 last_normal;
  double last_normal_force = 0.0;
  double last_normal_elastic = 0.0;  // its elastic part, k_n A0 / (a_i + a_j)
  double last_tangential_force = 0.0;
  bool last_sliding = false;
  // A face that kept the pair apart at the last step, tried first at the next (a cache: the
  // answer is the same without it, so checkpoints do not keep it).
  SeparationMemory separation;

  bool operator<(const ContactPair& o) const { return i < o.i || (i == o.i && j < o.j); }
};

}  // namespace kerf
