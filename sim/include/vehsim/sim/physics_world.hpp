// A Bullet dynamics world built from a vehsim World: heightfield ground and static wall boxes,
// stepped at the course's fixed 0.02 s. Not thread-safe; separate instances are independent.
#pragma once

#include "vehsim/core/rules.hpp"
#include "vehsim/worlds/world.hpp"

#include <memory>
#include <set>
#include <vector>

class btCollisionObject;
class btDiscreteDynamicsWorld;

namespace vehsim {

struct Track;

/// The static world: the ground, the wall boxes, and a circuit's barriers (boxes standing
/// outside its edges).
class PhysicsWorld {
 public:
  explicit PhysicsWorld(const World& world);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  btDiscreteDynamicsWorld& dynamics();
  /// Advances exactly one fixed step of rules::kStepS (no sub-stepping, no interpolation).
  void step();
  int wall_count() const { return static_cast<int>(walls_.size()); }
  /// Walls and ground touching `body` (contact distance <= 0) after the last step. Wall boxes
  /// stand from their WallSpan's bottom to far above its top: no vehicle passes over a wall.
  std::set<const btCollisionObject*> obstacles_touching(const btCollisionObject* body) const;

 private:
  void add_walls(const World& world);
  void add_barriers(const Track& track);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<const btCollisionObject*> walls_;
};

}  // namespace vehsim
