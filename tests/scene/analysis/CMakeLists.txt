# scene/analysis tests: likelihood, DDMCMC, prior, the analysis, the scene graph.
ksmc_add_test(scene_likelihood_test SOURCES likelihood_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_ddmcmc_test SOURCES ddmcmc_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_prior_test SOURCES prior_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_analyze_test SOURCES analyze_test.cpp LIBS ksmc::scene nlohmann_json::nlohmann_json)
ksmc_add_test(scene_graph_test SOURCES scene_graph_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_sensors_test SOURCES sensors_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_soft_evidence_test SOURCES soft_evidence_test.cpp LIBS ksmc::scene)
ksmc_add_test(scene_extended_rules_test SOURCES extended_rules_test.cpp LIBS ksmc::scene)
