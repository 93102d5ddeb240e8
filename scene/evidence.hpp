#pragma once
/// Evidence generation (paper, section "Evidence Generation"): the scene predicates computed from
/// oriented boxes in the table frame. Contact and intersection come from box-box queries (FCL,
/// cross-checked against an exact separating-axis test), classified with tolerances.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace ksmc::scene {

struct EvidenceOptions {
  double contact_distance_m = 0.005;   ///< gap up to which two boxes touch (paper: 0.5 cm)
  double intersect_depth_m = 0.002;    ///< penetration depth beyond which boxes intersect
  double vertical_angle_rad = 0.0873;  ///< a box axis within this angle of table z is vertical (5 deg)
  double higher_margin_m = 0.0;        ///< higher(a,b) needs z_a > z_b + margin (see docs)
  [[nodiscard]] std::string validate() const;  ///< name of the bad field with reason, or empty
};

/// How a pair was classified, for --explain.
struct PairEvidence {
  std::uint32_t a = 0, b = 0;   ///< body indices: 0 = table, i + 1 = objects[i]
  double distance = 0;          ///< separation (> 0) or -penetration depth (<= 0), metres
  bool contact = false;
  bool intersect = false;
  bool contained = false;       ///< one box inside the other
  std::string reason;           ///< which classification rule fired, in words
};

/// The scene graph evidence of one pose hypothesis. Bodies are indexed 0 = table, i+1 = object i.
struct SceneEvidence {
  std::size_t num_bodies = 0;
  std::vector<std::uint8_t> stable;       ///< per body
  std::vector<std::uint8_t> hover;        ///< per body
  std::vector<std::uint8_t> contact;      ///< num_bodies^2, symmetric, zero diagonal
  std::vector<std::uint8_t> intersect;    ///< num_bodies^2, symmetric, zero diagonal
  std::vector<std::uint8_t> higher;       ///< num_bodies^2: higher[a*n+b] = a higher than b
  std::vector<PairEvidence> pairs;        ///< every pair a < b
  [[nodiscard]] bool at(const std::vector<std::uint8_t>& m, std::size_t a, std::size_t b) const {
    return m[a * num_bodies + b] != 0;
  }
};

/// Evidence for the given object poses (table frame, one per scene object, in order).
SceneEvidence compute_evidence(const Scene& scene, std::span<const Pose> object_poses,
                               const EvidenceOptions& options);
/// Evidence for the scene's own poses.
SceneEvidence compute_evidence(const Scene& scene, const EvidenceOptions& options);

}  // namespace ksmc::scene
