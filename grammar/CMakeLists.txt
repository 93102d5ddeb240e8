# The .mln/.db/query grammars (Spirit X3), AST, diagnostics.
add_library(ksmc_grammar
  source.cpp
  diagnostics.cpp
)
add_library(ksmc::grammar ALIAS ksmc_grammar)
ksmc_target_defaults(ksmc_grammar)
target_link_libraries(ksmc_grammar PUBLIC Boost::headers)
