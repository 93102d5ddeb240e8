# `ksmc fmt`: canonical layout of .mln and .db files (white space only; checked by re-parsing).
add_library(ksmc_format
  tokens.cpp
  layout.cpp
  format.cpp
  diff.cpp
)
add_library(ksmc::format ALIAS ksmc_format)
ksmc_target_defaults(ksmc_format)
ksmc_unity_build(ksmc_format)
target_link_libraries(ksmc_format PUBLIC ksmc::grammar)
