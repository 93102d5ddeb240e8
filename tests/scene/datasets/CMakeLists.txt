# scene/datasets tests: synthetic scenes, evaluation, BOP import.
ksmc_add_test(scene_synth_test SOURCES synth_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_bop_import_test SOURCES bop_import_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_eval_test SOURCES eval_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_bop_results_test SOURCES bop_results_test.cpp LIBS ksmc::scene)
