# Scene tests, mirroring scene/: one folder a stage (test_boxes.hpp and synthetic_scene.hpp are
# shared helpers).
foreach(stage model evidence analysis datasets imaging)
  add_subdirectory(${stage})
endforeach()
