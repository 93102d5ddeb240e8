# scene/imaging tests: object database, renderer, pose estimation (each under a few seconds).
ksmc_add_test(scene_imaging_test SOURCES object_db_test.cpp render_test.cpp detect_test.cpp
              refine_dense_test.cpp verify_test.cpp
              detect_checks_test.cpp db_views_test.cpp
              LIBS ksmc::scene_imaging nlohmann_json::nlohmann_json)
