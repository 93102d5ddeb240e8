ksmc_add_test(infer_exact_test SOURCES exact_test.cpp world_state_test.cpp LIBS ksmc_infer)
ksmc_add_test(infer_samplers_test SOURCES mcsat_test.cpp gibbs_test.cpp sample_sat_test.cpp LIBS ksmc_infer)
ksmc_add_test(infer_maxwalksat_test SOURCES maxwalksat_test.cpp LIBS ksmc_infer)
ksmc_add_test(infer_chains_test SOURCES chains_test.cpp options_test.cpp LIBS ksmc_infer)
ksmc_add_test(infer_end_to_end_test SOURCES end_to_end_test.cpp
              LIBS ksmc_infer ksmc_ground ksmc_model ksmc::grammar)
ksmc_add_test(infer_defaults_test SOURCES defaults_test.cpp rockit_test.cpp
              LIBS ksmc_infer ksmc_ground ksmc_model ksmc::grammar)
ksmc_add_test(infer_hard_models_test SOURCES hard_models_test.cpp
              LIBS ksmc_infer ksmc_ground ksmc_model ksmc::grammar)
