# scene/model: the scene (objects, boxes, camera, table frame), scene files and their validation.
add_library(ksmc_scene_model
  io.cpp
  json_read.cpp
  constant_name.cpp
  box.cpp
  camera.cpp
)
add_library(ksmc::scene_model ALIAS ksmc_scene_model)
ksmc_target_defaults(ksmc_scene_model)
ksmc_unity_build(ksmc_scene_model)
target_link_libraries(ksmc_scene_model
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt)
