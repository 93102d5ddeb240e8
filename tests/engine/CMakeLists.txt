# Engine tests, one folder per stage (mirrors engine/).
foreach(stage model ground infer learn)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()
