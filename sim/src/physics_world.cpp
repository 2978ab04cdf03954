#include "vehsim/sim/physics_world.hpp"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <btBulletDynamicsCommon.h>

#include "vehsim/worlds/track.hpp"

#include <algorithm>
#include <cmath>

namespace vehsim {

namespace {
constexpr int kWallTag = 1;    // btCollisionObject user index of wall boxes
constexpr int kGroundTag = 2;  // and of the ground
// Wall boxes reach this far above their drawn top (WallSpan), so no vehicle crosses a wall by
// climbing: walls are infinitely tall for a flying drone.
constexpr double kWallShaftM = 1000.0;
// A circuit's barriers are boxes this thick standing outside its edges, each this much longer
// than its piece of edge so that neighbours meet at a corner.
constexpr double kBarrierThicknessM = 0.5;
constexpr double kBarrierOverlapM = 0.05;
// Barrier pieces per static body (a compound of their boxes): 32 pieces are about 80 m of one
// track's two edges.
constexpr std::size_t kBarrierPiecesPerBody = 32;
// Bullet's default pools hold 4096 contact manifolds and collision algorithms, zeroed at every
// world's construction (a race touches a few); beyond a pool Bullet allocates from the heap.
constexpr int kCollisionPoolSize = 64;

btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = kCollisionPoolSize;
  info.m_defaultMaxCollisionAlgorithmPoolSize = kCollisionPoolSize;
  return info;
}
}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config{small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<double> heights;  // the heightfield shape reads this in place
  std::unique_ptr<btHeightfieldTerrainShape> ground_shape;
  std::vector<std::unique_ptr<btBoxShape>> box_shapes;
  std::vector<std::unique_ptr<btCompoundShape>> compound_shapes;
  std::vector<std::unique_ptr<btRigidBody>> objects;

  /// Static bodies are rigid bodies of zero mass: the raycast vehicle's wheels only see those.
  btRigidBody* add_static(btCollisionShape* shape, const btTransform& t) {
    btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
    info.m_startWorldTransform = t;
    info.m_friction = 1.0;
    objects.push_back(std::make_unique<btRigidBody>(info));
    world.addRigidBody(objects.back().get());
    return objects.back().get();
  }
};

PhysicsWorld::PhysicsWorld(const World& w) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world.setGravity(btVector3(0, -rules::kGravityMps2, 0));
  m.world.getSolverInfo().m_splitImpulse = 1;
  // Walls and ground never move: their bounding boxes are set once, not refreshed every step.
  m.world.setForceUpdateAllAabbs(false);

  // Ground. Bullet's heightfield is indexed (width along x, length along z) with unit spacing,
  // scaled here to the grid's node spacing, and is centred on its own AABB: the midpoint of the
  // x–z extent and the middle of [min_height, max_height].
  const HeightField& hf = w.ground;
  m.heights.resize(hf.height_m.size());
  for (int ix = 0; ix < hf.x_nodes; ++ix)
    for (int iz = 0; iz < hf.z_nodes; ++iz)
      m.heights[static_cast<std::size_t>(iz) * hf.x_nodes + ix] =
          hf.height_m[static_cast<std::size_t>(ix) * hf.z_nodes + iz];
  const double h_min = hf.min_height_m(), h_max = hf.max_height_m();
  m.ground_shape =
      std::make_unique<btHeightfieldTerrainShape>(hf.x_nodes, hf.z_nodes, m.heights.data(), h_min, h_max, 1, false);
  const double sx = (w.grid.x_high_m - w.grid.x_low_m) / (hf.x_nodes - 1);
  const double sz = (w.grid.z_high_m - w.grid.z_low_m) / (hf.z_nodes - 1);
  m.ground_shape->setLocalScaling(btVector3(sx, 1.0, sz));
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(0.5 * (w.grid.x_low_m + w.grid.x_high_m), 0.5 * (h_min + h_max),
                        0.5 * (w.grid.z_low_m + w.grid.z_high_m)));
  m.add_static(m.ground_shape.get(), t)->setUserIndex(kGroundTag);

  add_walls(w);
  if (w.is_circuit()) add_barriers(*w.track);
}

void PhysicsWorld::add_walls(const World& w) {
  Impl& m = *impl_;
  // Walls: one static box per merged rectangle, over its vertical span.
  for (std::size_t k = 0; k < w.walls.size(); ++k) {
    const Box2& b = w.walls[k];
    const double bottom_m = w.wall_spans[k].bottom_m, top_m = w.wall_spans[k].top_m + kWallShaftM;
    const GroundPoint c = b.centre(), half = 0.5 * b.size();
    auto shape = std::make_unique<btBoxShape>(btVector3(half.x(), 0.5 * (top_m - bottom_m), half.y()));
    btTransform bt;
    bt.setIdentity();
    bt.setOrigin(btVector3(c.x(), 0.5 * (bottom_m + top_m), c.y()));
    btRigidBody* wall = m.add_static(shape.get(), bt);
    wall->setUserIndex(kWallTag);
    walls_.push_back(wall);
    m.box_shapes.push_back(std::move(shape));
  }
}

void PhysicsWorld::add_barriers(const Track& track) {
  Impl& m = *impl_;
  const WallSpan span;
  const double bottom_m = span.bottom_m, top_m = span.top_m + kWallShaftM;
  // Neighbouring pieces go into one static body, a compound of their boxes: a world's step costs
  // a little for every body it holds, and a track has thousands of pieces.
  for (std::size_t first = 0; first < track.barriers.size(); first += kBarrierPiecesPerBody) {
    auto compound = std::make_unique<btCompoundShape>();
    const std::size_t last = std::min(track.barriers.size(), first + kBarrierPiecesPerBody);
    for (std::size_t k = first; k < last; ++k) {
      const TrackBarrier& b = track.barriers[k];
      const GroundPoint along = b.b_m - b.a_m;
      const GroundPoint c = 0.5 * (b.a_m + b.b_m) + 0.5 * kBarrierThicknessM * b.outward;
      auto box = std::make_unique<btBoxShape>(
          btVector3(0.5 * along.norm() + kBarrierOverlapM, 0.5 * (top_m - bottom_m), 0.5 * kBarrierThicknessM));
      // The box's local x runs along the edge: a turn about +y taking +x to (along.x, along.y)
      // on the ground, whose y is vehsim's z (a turn by -atan2 about +y, y up).
      btTransform bt;
      bt.setIdentity();
      bt.setRotation(btQuaternion(btVector3(0, 1, 0), -std::atan2(along.y(), along.x())));
      bt.setOrigin(btVector3(c.x(), 0.5 * (bottom_m + top_m), c.y()));
      compound->addChildShape(bt, box.get());
      m.box_shapes.push_back(std::move(box));
    }
    btTransform origin;
    origin.setIdentity();
    btRigidBody* wall = m.add_static(compound.get(), origin);
    wall->setUserIndex(kWallTag);
    walls_.push_back(wall);
    m.compound_shapes.push_back(std::move(compound));
  }
}

PhysicsWorld::~PhysicsWorld() {
  for (auto& o : impl_->objects) impl_->world.removeRigidBody(o.get());
}

btDiscreteDynamicsWorld& PhysicsWorld::dynamics() { return impl_->world; }

void PhysicsWorld::step() { impl_->world.stepSimulation(rules::kStepS, 0, rules::kStepS); }

std::set<const btCollisionObject*> PhysicsWorld::obstacles_touching(const btCollisionObject* body) const {
  std::set<const btCollisionObject*> out;
  btDispatcher* d = impl_->world.getDispatcher();
  for (int k = 0; k < d->getNumManifolds(); ++k) {
    const btPersistentManifold* mf = d->getManifoldByIndexInternal(k);
    const btCollisionObject* a = mf->getBody0();
    const btCollisionObject* b = mf->getBody1();
    const btCollisionObject* other = a == body ? b : (b == body ? a : nullptr);
    if (!other || (other->getUserIndex() != kWallTag && other->getUserIndex() != kGroundTag)) continue;
    for (int c = 0; c < mf->getNumContacts(); ++c)
      if (mf->getContactPoint(c).getDistance() <= 0.0) {
        out.insert(other);
        break;
      }
  }
  return out;
}

}  // namespace vehsim
