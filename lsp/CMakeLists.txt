# `ksmc lsp`: a Language Server Protocol server for .mln and .db files (docs/editing.md).
# Depends on the grammar, the model checks and the formatter only (no scene code, no OpenCV).
add_library(ksmc_lsp
  text.cpp
  transport.cpp
  analysis.cpp
  protocol.cpp
  server.cpp
  features.cpp
)
add_library(ksmc::lsp ALIAS ksmc_lsp)
ksmc_target_defaults(ksmc_lsp)
ksmc_unity_build(ksmc_lsp)
target_link_libraries(ksmc_lsp PUBLIC ksmc::grammar ksmc_model ksmc::format
                      nlohmann_json::nlohmann_json)
