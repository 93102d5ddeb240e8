add_library(ksmc_model
  model.cpp
  normal_form.cpp
)
ksmc_target_defaults(ksmc_model)
target_link_libraries(ksmc_model PUBLIC ksmc::grammar)
