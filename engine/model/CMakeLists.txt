add_library(ksmc_model
  model.cpp
  normal_form.cpp
  alchemy_cnf.cpp
  builder.cpp
  declarations.cpp
  formula_builder.cpp
  expansion.cpp
  evidence_builder.cpp
  numeric.cpp
  weight_expr.cpp
  model_text.cpp
  evidence_warnings.cpp
)
ksmc_target_defaults(ksmc_model)
ksmc_unity_build(ksmc_model)
target_link_libraries(ksmc_model PUBLIC ksmc::grammar PRIVATE fmt::fmt)
