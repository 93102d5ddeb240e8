# scene/render: pictures and reports: the scene graph (DOT text; rendered by Graphviz), the
# overlay over the camera view, line plots, the JSON report.
#
# The pictures (Graphviz, OpenCV drawing, PNG) are also built as the module ksmc-scene-draw.so,
# which the scene commands load only when they draw (draw_module.hpp, docs/startup.md): ksmc-scene
# itself links ksmc::scene_report and none of OpenCV or Graphviz.
add_library(ksmc_scene_report STATIC
  report.cpp
  graph_dot.cpp
)
add_library(ksmc::scene_report ALIAS ksmc_scene_report)
ksmc_target_defaults(ksmc_scene_report)
ksmc_unity_build(ksmc_scene_report)
target_link_libraries(ksmc_scene_report
  PUBLIC ksmc::scene_analysis
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt)

# The drawing code, compiled once as position-independent objects for both the module and the
# static library the tests link.
add_library(ksmc_scene_draw_objects OBJECT
  graph_render.cpp
  overlay.cpp
  plot.cpp
  png.cpp
)
ksmc_target_defaults(ksmc_scene_draw_objects)
ksmc_unity_build(ksmc_scene_draw_objects)
set_target_properties(ksmc_scene_draw_objects PROPERTIES POSITION_INDEPENDENT_CODE ON
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(ksmc_scene_draw_objects
  PUBLIC Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc PkgConfig::STB PkgConfig::GVC fmt::fmt)

# Everything in one static library, for the tests and benchmarks (ksmc::scene).
add_library(ksmc_scene_render STATIC $<TARGET_OBJECTS:ksmc_scene_draw_objects>)
add_library(ksmc::scene_render ALIAS ksmc_scene_render)
ksmc_target_defaults(ksmc_scene_render)
target_link_libraries(ksmc_scene_render
  PUBLIC ksmc::scene_report
  PRIVATE opencv_core opencv_imgproc PkgConfig::STB PkgConfig::GVC fmt::fmt)

# The module. It carries its own position-independent copy of the camera projection (the one
# piece of scene/model the overlay calls), so it needs nothing from the executable.
add_library(ksmc-scene-draw MODULE draw_module.cpp ${PROJECT_SOURCE_DIR}/scene/model/camera.cpp
            $<TARGET_OBJECTS:ksmc_scene_draw_objects>)
ksmc_target_defaults(ksmc-scene-draw)
set_target_properties(ksmc-scene-draw PROPERTIES
  PREFIX "" POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  # Beside ksmc-scene in the build tree, where it looks for the module.
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli)
target_link_libraries(ksmc-scene-draw
  PRIVATE Eigen3::Eigen opencv_core opencv_imgproc PkgConfig::STB PkgConfig::GVC fmt::fmt)
if(NOT KSMC_SANITIZE AND NOT KSMC_BUILD_FUZZ)
  # Everything the module calls is in it or in its libraries (sanitizer runtimes live in the
  # executable instead).
  target_link_options(ksmc-scene-draw PRIVATE -Wl,--no-undefined)
endif()
install(TARGETS ksmc-scene-draw LIBRARY DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/ksmc)
