#include "physics/fracture/fracture_module.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "world/world.h"

namespace kerf {

namespace {

bool same_polygon(const ConvexPolygon& a, const ConvexPolygon& b) {
  if (a.size() != b.size()) return false;
  for (int v = 0; v < a.size(); ++v) {
    if (!(a[v] == b[v])) return false;
  }
  return true;
}

}  // namespace

FractureModule::FractureModule(FractureSettings settings, int first_slot, int slots, PeriodicWindow window)
    : settings_(settings), first_slot_(first_slot), slots_(slots), window_(window) {
  validate_indentation_parameters(settings_.indentation);
  validate_event_rule_parameters(settings_.events);
}

void FractureModule::after_step(World& world) {
  pending_.clear();
  if (settings_.scope == EventScope::kGrain) {
    feed_grain_rules(world);
  } else {
    feed_contact_rules(world);
  }
  if (pending_.empty()) return;
  for (const Pending& p : pending_) remove_fragment(world, p);
  world.rebuild_pair_list();
}

void FractureModule::feed_grain_rules(World& world) {
  if (grain_rules_.empty()) {
    const int n = world.body_count();
    const GrainEventParameters parameters{settings_.events.critical_force, settings_.events.hysteresis};
    grain_slot_.assign(static_cast<size_t>(n), -1);
    for (int b = 0; b < n; ++b) {
      if (world.spec(b).kind != BodyKind::kFree) continue;
      grain_slot_[b] = static_cast<int>(grains_.size());
      grains_.push_back(b);
    }
    grain_rules_.assign(grains_.size(), GrainEventRule(parameters));
    loads_.resize(grains_.size());
    for (const auto& [grain, memory] : pending_grain_memories_) {
      if (grain >= grain_slot_.size() || grain_slot_[grain] < 0) {
        throw std::invalid_argument("fracture checkpoint: body " + std::to_string(grain) + " is not a grain of this world");
      }
      grain_rules_[grain_slot_[grain]].restore(memory);
    }
    pending_grain_memories_.clear();
  }
  std::fill(loads_.begin(), loads_.end(), GrainLoad{});
  const bool elastic_only = settings_.event_force == EventForce::kElastic;
  // Each grain's load: its forces on every piece it touches, at their force-weighted mean point
  // (taken relative to the grain across the periodic seam), with their mean normal.
  world.for_each_contact([&](int i, int j, double total, double elastic, Vec2 point, Vec2 normal) {
    // Surface slots come before the grains, so i is the surface and the normal points from
    // the surface into the grain: out of the surface.
    if (!is_slot(i) || world.spec(j).kind != BodyKind::kFree) return;
    const double force = elastic_only ? std::max(0.0, elastic) : total;
    if (!(force > 0.0)) return;
    GrainLoad& l = loads_[grain_slot_[j]];
    const Vec2 grain = world.position(j);
    const Vec2 relative{window_.periodic() ? window_.minimum_image(point.x - grain.x) : point.x - grain.x,
                        point.y - grain.y};
    l.force += force;
    l.point = l.point + force * relative;
    l.normal = l.normal + force * normal;
  });
  const auto span = [this](double force) {
    return 2.0 * fragment_half_length(force, settings_.indentation);
  };
  const auto slide = [this](Vec2 from, Vec2 to) {
    const Vec2 d = to - from;
    return Vec2{window_.periodic() ? window_.minimum_image(d.x) : d.x, d.y};
  };
  for (size_t k = 0; k < grains_.size(); ++k) {
    const int g = grains_[k];
    GrainLoad& l = loads_[k];
    GrainEventRule& rule = grain_rules_[k];
    if (l.force > 0.0) {
      l.point = world.position(g) + (1.0 / l.force) * l.point;
      const double length = norm(l.normal);
      l.normal = length > 0.0 ? (1.0 / length) * l.normal : Vec2{0.0, 1.0};
      peak_normal_force_ = std::max(peak_normal_force_, l.force);
    } else if (rule.idle()) {
      continue;  // not touching the surface, nothing pending: nothing to do
    }
    if (const std::optional<GrainEvent> e = rule.update(l, span, slide)) {
      pending_.push_back({g, e->force, e->point, e->normal});
    }
  }
}

void FractureModule::feed_contact_rules(World& world) {
  const int64_t step = world.steps();
  const bool elastic_only = settings_.event_force == EventForce::kElastic;
  world.for_each_contact([&](int i, int j, double total, double elastic, Vec2 point, Vec2 normal) {
    const double force = elastic_only ? std::max(0.0, elastic) : total;
    // Surface slots come before the grains, so i is the surface and the normal points from
    // the surface into the grain: out of the surface.
    if (!is_slot(i) || world.spec(j).kind != BodyKind::kFree) return;
    auto [it, fresh] = episodes_.try_emplace({i, j}, Episode{FractureEventRule(settings_.events), {}, {}, step});
    Episode& e = it->second;
    e.seen_at = step;
    peak_normal_force_ = std::max(peak_normal_force_, force);
    const std::optional<FractureEvent> fired = e.rule.update(force);
    if (e.rule.peak_updated()) {
      e.peak_point = point;
      e.peak_normal = normal;
    }
    if (fired) pending_.push_back({j, fired->peak_force, e.peak_point, e.peak_normal});
  });
  // Contacts that ended this step: a pending armed peak still fires.
  for (auto it = episodes_.begin(); it != episodes_.end();) {
    if (it->second.seen_at == step) {
      ++it;
      continue;
    }
    if (const std::optional<FractureEvent> fired = it->second.rule.end_contact()) {
      pending_.push_back({it->first.second, fired->peak_force, it->second.peak_point, it->second.peak_normal});
    }
    it = episodes_.erase(it);
  }
}

void FractureModule::remove_fragment(World& world, const Pending& p) {
  const IndentationCracks cracks = indentation_cracks(p.force, settings_.indentation);
  if (!cracks.above_critical) return;
  const Fragment fragment = indentation_fragment(p.point, p.normal, p.force, settings_.indentation, settings_.fragment);
  const Aabb fragment_box = bounding_box(fragment.world_polygon().vertices());

  // The pieces the fragment may cut, grouped by the periodic image of the fragment they meet.
  RemovalEvent event{world.time(), p.point.x, p.force, cracks.lateral_length, cracks.lateral_depth,
                     cracks.median_depth, 0.0, p.grain};
  for (int shift = -1; shift <= 1; ++shift) {
    if (shift != 0 && !window_.periodic()) continue;
    const Vec2 offset{shift * window_.length, 0.0};
    const Aabb box{fragment_box.lo + offset, fragment_box.hi + offset};
    std::vector<int> slots;
    std::vector<ConvexPolygon> pieces;
    for (int s = first_slot_; s < first_slot_ + slots_; ++s) {
      if (!world.active(s)) continue;
      const ConvexPolygon piece = world.polygon(s);
      if (!overlaps(bounding_box(piece.vertices()), box)) continue;
      slots.push_back(s);
      pieces.push_back(piece);
    }
    if (pieces.empty()) continue;
    Fragment shifted = fragment;
    shifted.origin += offset;
    const SurfaceCut cut = cut_surface(pieces, shifted, settings_.cut);
    if (cut.cut_polygons == 0) continue;
    // The first piece of each cut polygon keeps its slot (untouched polygons stay as they are);
    // further pieces take free slots; a polygon the fragment covered frees its slot.
    std::vector<char> slot_used(slots.size(), 0);
    std::vector<int> changed;
    int next_free = first_slot_;
    for (size_t k = 0; k < cut.surface.size(); ++k) {
      const int parent = cut.parent[k];
      int slot;
      if (!slot_used[parent]) {
        slot_used[parent] = 1;
        slot = slots[parent];
        if (cut.cut_polygons > 0 && same_polygon(world.spec(slot).shape, cut.surface[k])) continue;  // untouched
      } else {
        while (next_free < first_slot_ + slots_ && world.active(next_free)) ++next_free;
        if (next_free == first_slot_ + slots_) {
          throw std::runtime_error("fracture: the surface has more pieces than its " + std::to_string(slots_) +
                                   " slots; raise surface.piece_capacity");
        }
        slot = next_free;
      }
      world.reshape_fixed_body(slot, cut.surface[k]);
      world.set_fixed_body_active(slot, true);
      changed.push_back(slot);
    }
    for (size_t k = 0; k < slots.size(); ++k) {
      if (!slot_used[k]) {
        world.set_fixed_body_active(slots[k], false);
        changed.push_back(slots[k]);
      }
    }
    event.removed_area += cut.removed_area;
    // Model 2's contact rules: contacts with reshaped pieces begin anew (the grain rules remember).
    for (auto it = episodes_.begin(); it != episodes_.end();) {
      bool touched = false;
      for (int c : changed) touched = touched || it->first.first == c;
      it = touched ? episodes_.erase(it) : std::next(it);
    }
  }
  if (event.removed_area > 0.0) {
    removed_area_ += event.removed_area;
    events_.push_back(event);
  }
}

}  // namespace kerf
