// libFuzzer target for the scene loader (scene/model/io.hpp, SCENE_FORMAT.md): parsing never
// crashes and every error names the file; a scene that loads writes to JSON that loads again to the
// same objects and poses; its evidence (for up to 12 objects) has finite distances and no NaN in
// its explanations.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_common.hpp"
#include "scene/evidence/evidence.hpp"
#include "scene/model/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace ksmc::scene;
  using ksmc::fuzz::check;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string name = ksmc::fuzz::kFuzzName;
  Scene scene;
  try {
    scene = parse_scene(text, name);
  } catch (const SceneError& e) {
    check(std::string(e.what()).rfind(name, 0) == 0);  // located: starts with the file
    return 0;
  }
  const std::string written = scene_to_json(scene);
  Scene back;
  try {
    back = parse_scene(written, name);
  } catch (const SceneError&) {
    check(false);  // what the loader accepts, the writer must write loadably
  }
  check(back.objects.size() == scene.objects.size());
  check(back.has_camera == scene.has_camera);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& a = scene.objects[i];
    const SceneObject& b = back.objects[i];
    check(a.id == b.id && a.constant == b.constant && a.cls == b.cls);
    check((a.half_extents - b.half_extents).cwiseAbs().maxCoeff() <= 1e-12);
    check((a.pose_table.matrix() - b.pose_table.matrix()).cwiseAbs().maxCoeff() <=
          1e-9 * (1 + a.pose_table.translation().norm()));
  }
  if (scene.objects.size() > 12) return 0;  // evidence is quadratic; 12 objects are plenty
  const SceneEvidence ev = compute_evidence(scene, {}, true);
  for (const PairEvidence& p : ev.pairs) {
    check(std::isfinite(p.distance));
    check(p.reason.find("nan") == std::string::npos && p.reason.find("inf") == std::string::npos);
  }
  return 0;
}
