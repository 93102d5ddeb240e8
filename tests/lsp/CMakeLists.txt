# Language server tests: unit tests of the pieces, JSON-RPC golden exchanges (one ctest entry per
# case folder, run_exchange.py), and Neovim's LSP client against the real server.
ksmc_add_test(lsp_test SOURCES text_test.cpp transport_test.cpp server_test.cpp LIBS ksmc::lsp)

find_package(Python3 REQUIRED COMPONENTS Interpreter)
file(GLOB exchange_cases RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/requests.jsonl)
foreach(requests ${exchange_cases})
  get_filename_component(case ${requests} DIRECTORY)
  add_test(NAME lsp.${case}
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/run_exchange.py
                   ${CMAKE_CURRENT_SOURCE_DIR}/${case} $<TARGET_FILE:ksmc>)
endforeach()

find_program(KSMC_NVIM nvim)
if(KSMC_NVIM)
  add_test(NAME lsp.nvim
           COMMAND ${KSMC_NVIM} --headless -u NONE -i NONE -n
                   -c "luafile ${CMAKE_CURRENT_SOURCE_DIR}/nvim_test.lua")
  set_tests_properties(lsp.nvim PROPERTIES TIMEOUT 60 ENVIRONMENT
    "KSMC=$<TARGET_FILE:ksmc>;KSMC_NVIM_FILE=${CMAKE_CURRENT_SOURCE_DIR}/nvim/model.mln")
else()
  message(STATUS "nvim not found: the Neovim LSP client test (lsp.nvim) is not registered")
endif()
