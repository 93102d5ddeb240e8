# scene/imaging: from images to scene files (issue #15, docs/scene-detect.md). The object
# database (boxes with face textures and their SIFT keypoints as 3D points), a ray-casting
# renderer of scenes into their cameras (tests and demos), and the paper's pose estimation
# (Algorithm 1) from a stereo pair or an RGB-D image. OpenCV's SIFT, FLANN and triangulation;
# Eigen's Umeyama; the final pose fit is the analysis' multi-view refinement
# (scene/analysis/pnp.hpp); PNG with stb (8-bit) and libpng (16-bit depth). Only ksmc-scene-imaging
# links it, so the other scene commands do not load OpenCV (docs/startup.md).
find_package(PNG REQUIRED)
add_library(ksmc_scene_imaging STATIC
  image_io.cpp
  texture.cpp
  box_faces.cpp
  pixel_rays.cpp
  object_db.cpp
  object_db_io.cpp
  object_db_binary.cpp
  descriptor_index.cpp
  render.cpp
  db_views.cpp
  stereo_match.cpp
  pose_hypotheses.cpp
  guided_match.cpp
  db_neighbours.cpp
  free_space.cpp
  table_plane.cpp
  detect.cpp
  detect_scene.cpp
  refine_dense.cpp
  verify.cpp
  verify_step.cpp
  debug_draw.cpp
)
add_library(ksmc::scene_imaging ALIAS ksmc_scene_imaging)
ksmc_target_defaults(ksmc_scene_imaging)
ksmc_unity_build(ksmc_scene_imaging)
target_link_libraries(ksmc_scene_imaging
  PUBLIC ksmc::scene_model ksmc::scene_analysis Eigen3::Eigen opencv_core opencv_imgproc opencv_features2d
         opencv_flann opencv_calib3d
  PRIVATE PkgConfig::STB PNG::PNG nlohmann_json::nlohmann_json fmt::fmt)
