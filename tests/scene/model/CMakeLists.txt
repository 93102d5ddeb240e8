# scene/model tests: boxes, camera, scene files and their validation.
ksmc_add_test(scene_box_test SOURCES box_test.cpp LIBS ksmc::scene_evidence)
ksmc_add_test(scene_io_test SOURCES io_test.cpp io_v2_test.cpp constant_name_test.cpp examples_test.cpp
              LIBS ksmc::scene)
ksmc_add_test(scene_camera_test SOURCES camera_test.cpp LIBS ksmc::scene opencv_core opencv_calib3d)
ksmc_add_test(scene_numbers_test SOURCES scene_numbers_test.cpp LIBS ksmc::scene)
