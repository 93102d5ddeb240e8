# scene/evidence tests: every predicate on hand-built and random scenes, the rules binding.
ksmc_add_test(scene_evidence_test SOURCES evidence_test.cpp evidence_property_test.cpp
              evidence_uncertainty_test.cpp evidence_rest_heights_test.cpp
              evidence_scope_test.cpp
              LIBS ksmc::scene_evidence)
ksmc_add_test(scene_rules_test SOURCES rules_test.cpp end_to_end_test.cpp LIBS ksmc::scene)
