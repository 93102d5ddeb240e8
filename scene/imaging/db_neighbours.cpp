// Database matches beyond the ratio test (docs/scene-detect.md "Pose estimation", step 3): a
// 3D point whose keypoint (left or right) has a face point of an object among its few nearest
// database neighbours is a candidate match of that point, even when a similar shape of another
// object is as near (procedural and real packaging repeat shapes). The triple draws from
// agreeing pairs and guided matching sort the right candidates from the wrong ones.
#include <algorithm>

#include "scene/imaging/detect.hpp"

namespace ksmc::scene {

bool same_db_point(const ObjectDb& db, int object_a, int point_a, int object_b, int point_b) {
  if (object_a < 0 || object_a != object_b) return false;
  const DbObject& o = db.objects[static_cast<std::size_t>(object_a)];
  return (o.point(point_a) - o.point(point_b)).norm() <= 0.005;
}

std::vector<std::pair<int, int>> near_neighbours(
    const ObjectDb& db, const std::vector<const std::vector<DbNeighbour>*>& lists, int k,
    double factor) {
  std::vector<std::pair<int, int>> out;
  const auto f2 = static_cast<float>(factor * factor);
  for (const std::vector<DbNeighbour>* list : lists) {
    if (list == nullptr || list->empty()) continue;
    const float reach = f2 * list->front().dist_sq;
    const std::size_t n = std::min(list->size(), static_cast<std::size_t>(std::max(0, k)));
    for (std::size_t i = 0; i < n && (*list)[i].dist_sq <= reach; ++i) {
      const DbNeighbour& a = (*list)[i];
      bool seen = false;
      for (const auto& [o, p] : out) seen = seen || same_db_point(db, a.object, a.point, o, p);
      if (!seen) out.emplace_back(a.object, a.point);
    }
  }
  return out;
}

}  // namespace ksmc::scene
