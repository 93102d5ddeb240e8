# Writes OUT (cli/version.hpp) from IN with the version and the commit (`git describe --always
# --dirty` of SOURCE_DIR, "unknown" without git), at every build; the file is rewritten only when
# its text changes, so only run_app.cpp recompiles after a new commit.
#   cmake -DIN=... -DOUT=... -DSOURCE_DIR=... -DPROJECT_VERSION=... [-DGIT=...] -P KsmcVersion.cmake
set(KSMC_GIT_COMMIT "unknown")
if(GIT)
  execute_process(COMMAND ${GIT} describe --always --dirty WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE _describe RESULT_VARIABLE _git_result
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(_git_result EQUAL 0 AND _describe)
    set(KSMC_GIT_COMMIT "${_describe}")
  endif()
endif()
configure_file(${IN} ${OUT} @ONLY)
