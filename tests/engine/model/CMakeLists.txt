ksmc_add_test(normal_form_test SOURCES normal_form_test.cpp LIBS ksmc_model)
ksmc_add_test(builder_test SOURCES builder_test.cpp LIBS ksmc_model)
ksmc_add_test(builder_expand_test SOURCES builder_expand_test.cpp LIBS ksmc_model)
