# scene/render: pictures and reports: the scene graph (Graphviz), the overlay over the camera
# view, line plots, the JSON report.
add_library(ksmc_scene_render
  graph_render.cpp
  overlay.cpp
  plot.cpp
  report.cpp
  png.cpp
)
add_library(ksmc::scene_render ALIAS ksmc_scene_render)
ksmc_target_defaults(ksmc_scene_render)
target_link_libraries(ksmc_scene_render
  PUBLIC ksmc::scene_analysis
  PRIVATE opencv_core opencv_imgproc PkgConfig::STB nlohmann_json::nlohmann_json PkgConfig::GVC
          fmt::fmt)
