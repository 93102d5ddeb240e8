#pragma once
/// Box-box queries through FCL (the only place that includes FCL). The evidence uses the exact
/// distance for pairs the separating-axis test leaves ambiguous; tests cross-check the two.

#include "scene/model/box.hpp"

namespace ksmc::scene {

/// Euclidean distance between two separated boxes (FCL distance(), GJK). Negative (FCL returns
/// -1) when the boxes overlap; 0 or a tiny value when they touch.
double fcl_box_distance(const Box& a, const Box& b);

/// FCL collide() with contacts enabled.
struct FclCollision {
  bool collided = false;  ///< FCL's verdict: exactly touching faces count as collided (depth 0)
  double depth = 0;       ///< largest reported penetration depth (may exceed the true one ~5 %)
};
FclCollision fcl_box_collide(const Box& a, const Box& b);

}  // namespace ksmc::scene
