# libFuzzer targets for the grammars. Added by the top level only with KSMC_BUILD_FUZZ=ON and
# clang (scripts/fuzz.sh configures build-fuzz that way). The grammar library is instrumented
# too (fuzzer-no-link), so coverage guides the fuzzer through the parser.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KSMC_BUILD_FUZZ needs clang (CXX=clang++), found ${CMAKE_CXX_COMPILER_ID}")
endif()
set(KSMC_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_compile_options(ksmc_grammar PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                       -fno-omit-frame-pointer)
foreach(target mln_parser_fuzz db_parser_fuzz)
  add_executable(${target} ${target}.cpp)
  ksmc_target_defaults(${target})
  target_link_libraries(${target} PRIVATE ksmc::grammar)
  target_compile_options(${target} PRIVATE ${KSMC_FUZZ_FLAGS})
  target_link_options(${target} PRIVATE ${KSMC_FUZZ_FLAGS})
endforeach()

# The model checks and the grounder, for model_check_fuzz (parse, build, print, CNF, ground).
foreach(lib ksmc_model ksmc_ground)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer)
endforeach()
add_executable(model_check_fuzz model_check_fuzz.cpp)
ksmc_target_defaults(model_check_fuzz)
target_link_libraries(model_check_fuzz PRIVATE ksmc::grammar ksmc_model ksmc_ground)
target_compile_options(model_check_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
target_link_options(model_check_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})

# The scene loader (and the evidence of what loads), for scene_json_fuzz. ksmc_scene is
# instrumented so coverage guides the fuzzer through the JSON reader and the validation.
foreach(lib ksmc_scene_model ksmc_scene_evidence)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer)
endforeach()
add_executable(scene_json_fuzz scene_json_fuzz.cpp)
ksmc_target_defaults(scene_json_fuzz)
target_link_libraries(scene_json_fuzz PRIVATE ksmc::scene_evidence)
target_compile_options(scene_json_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
target_link_options(scene_json_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})

# The language server: message framing, JSON-RPC handling and every feature on what it reads.
foreach(lib ksmc_lsp ksmc_format)
  target_compile_options(${lib} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer)
endforeach()
add_executable(lsp_server_fuzz lsp_server_fuzz.cpp)
ksmc_target_defaults(lsp_server_fuzz)
target_link_libraries(lsp_server_fuzz PRIVATE ksmc::lsp)
target_compile_options(lsp_server_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
target_link_options(lsp_server_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})

# The formatter: meaning kept and idempotent on every input that parses.
add_executable(fmt_fuzz fmt_fuzz.cpp)
ksmc_target_defaults(fmt_fuzz)
target_link_libraries(fmt_fuzz PRIVATE ksmc::format)
target_compile_options(fmt_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
target_link_options(fmt_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})

find_package(PNG REQUIRED)
# The binary object database reader and the saved descriptor index it carries: the four sources
# they need, instrumented, without the rest of scene/imaging (OpenCV's core and FLANN as they are).
add_executable(object_db_fuzz object_db_fuzz.cpp
  ${PROJECT_SOURCE_DIR}/scene/imaging/object_db_binary.cpp
  ${PROJECT_SOURCE_DIR}/scene/imaging/descriptor_index.cpp
  ${PROJECT_SOURCE_DIR}/scene/imaging/image_io.cpp
  ${PROJECT_SOURCE_DIR}/scene/imaging/box_faces.cpp)
ksmc_target_defaults(object_db_fuzz)
target_link_libraries(object_db_fuzz PRIVATE Eigen3::Eigen opencv_core opencv_imgproc opencv_flann PkgConfig::STB
                      PNG::PNG fmt::fmt)
target_compile_options(object_db_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
target_link_options(object_db_fuzz PRIVATE ${KSMC_FUZZ_FLAGS})
