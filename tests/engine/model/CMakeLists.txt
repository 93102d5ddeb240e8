ksmc_add_test(normal_form_test SOURCES normal_form_test.cpp LIBS ksmc_model)
