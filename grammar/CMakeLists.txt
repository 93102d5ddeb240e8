# The .mln/.db/query grammars (Spirit X3), AST, diagnostics.
# All X3 rules live in one translation unit (x3/grammar.cpp) to keep the compile time down.
add_library(ksmc_grammar
  source.cpp
  diagnostics.cpp
  scan.cpp
  mln_parser.cpp
  db_parser.cpp
  db_simple_line.cpp
  print.cpp
  dialect.cpp
  dialect_syntax.cpp
  numeric_expr.cpp
  x3/grammar.cpp
)
add_library(ksmc::grammar ALIAS ksmc_grammar)
ksmc_target_defaults(ksmc_grammar)
ksmc_unity_build(ksmc_grammar)
target_link_libraries(ksmc_grammar PUBLIC Boost::headers)
