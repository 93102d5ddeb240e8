// The cache key of a scene graph (declared in scene/analysis/prior.hpp); kept apart from the prior
// so code that only compares evidence does not pull in grounding.
#include "scene/analysis/prior.hpp"

namespace ksmc::scene {

std::string evidence_key(const SceneEvidence& ev) {
  std::string key;
  key.reserve(2 * ev.num_bodies + 3 * ev.num_bodies * ev.num_bodies + 8);
  key.append(std::to_string(ev.num_bodies)).push_back(':');
  for (const auto* v : {&ev.stable, &ev.hover, &ev.contact, &ev.intersect, &ev.higher}) {
    for (auto b : *v) key.push_back(b ? '1' : '0');
    key.push_back('|');
  }
  return key;
}

}  // namespace ksmc::scene
