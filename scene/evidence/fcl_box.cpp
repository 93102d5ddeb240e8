#include "scene/evidence/fcl_box.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <memory>

namespace ksmc::scene {
namespace {

// fcl::Boxd takes FULL side lengths.
fcl::CollisionObjectd make_object(const Box& box) {
  auto shape = std::make_shared<fcl::Boxd>(2.0 * box.half_extents);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = box.axes;
  tf.translation() = box.centre;
  return fcl::CollisionObjectd(shape, tf);
}

}  // namespace

double fcl_box_distance(const Box& a, const Box& b) {
  const auto oa = make_object(a);
  const auto ob = make_object(b);
  fcl::DistanceRequestd request;
  fcl::DistanceResultd result;
  fcl::distance(&oa, &ob, request, result);
  return result.min_distance;
}

FclCollision fcl_box_collide(const Box& a, const Box& b) {
  const auto oa = make_object(a);
  const auto ob = make_object(b);
  fcl::CollisionRequestd request(8, true);
  fcl::CollisionResultd result;
  fcl::collide(&oa, &ob, request, result);
  FclCollision out;
  out.collided = result.isCollision();
  for (std::size_t i = 0; i < result.numContacts(); ++i)
    out.depth = std::max(out.depth, result.getContact(i).penetration_depth);
  return out;
}

}  // namespace ksmc::scene
