# `cmake --install` and the Debian package (docs/install.md). Layout under the prefix:
#   bin/ksmc                                 the MLN commands
#   libexec/ksmc/ksmc-scene                  the scene commands (run by `ksmc scene ...`)
#   libexec/ksmc/ksmc-scene-draw.so          the pictures, loaded by ksmc-scene when it draws
#   share/ksmc/rules/, share/ksmc/examples/  the table-top rules, example scenes and models
#   share/man/man1/ksmc*.1                   man pages from the --help texts (help2man)
#   share/bash-completion/completions/ksmc   bash completion
# The executables are installed by cli/CMakeLists.txt.
set(KSMC_DATA_DIR ${CMAKE_INSTALL_DATADIR}/ksmc)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/rules/ DESTINATION ${KSMC_DATA_DIR}/rules)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${KSMC_DATA_DIR}/examples)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/ksmc.bash-completion
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME ksmc)

# Man pages: one for ksmc and one per command, from `--help` and `--version`.
find_program(KSMC_HELP2MAN help2man)
if(KSMC_HELP2MAN)
  set(man_pages "")
  foreach(page ksmc check ground infer learn scene)
    if(page STREQUAL "ksmc")
      set(name ksmc)
      set(program $<TARGET_FILE:ksmc>)
      set(what "Markov logic networks and knowledge-supervised MCMC for table-top scenes")
    else()
      # help2man names the page after the program: a two-line wrapper `ksmc-infer` = `ksmc infer`.
      set(name ksmc-${page})
      set(program ${CMAKE_CURRENT_BINARY_DIR}/man/bin/${name})
      file(GENERATE OUTPUT ${program}
           CONTENT "#!/bin/sh\nexec \"$<TARGET_FILE:ksmc>\" ${page} \"$@\"\n"
           FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                            WORLD_READ WORLD_EXECUTE)
      set(what "the ksmc ${page} command")
    endif()
    set(out ${CMAKE_CURRENT_BINARY_DIR}/man/${name}.1)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${KSMC_HELP2MAN} --no-info --no-discard-stderr --name=${what}
              --version-string=${PROJECT_VERSION} --output=${out} ${program}
      DEPENDS ksmc ksmc-scene
      COMMENT "Man page ${name}.1"
      VERBATIM)
    list(APPEND man_pages ${out})
  endforeach()
  add_custom_target(ksmc_man ALL DEPENDS ${man_pages})
  install(FILES ${man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (scripts/setup.sh --test installs it)")
endif()

# The Debian package: cpack -G DEB in the build folder (Depends from dpkg-shlibdeps).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME ksmc)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "ksmc developers <ksmc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Markov logic networks and knowledge-supervised MCMC for table-top scenes")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Graphviz renders through plugins it loads at run time (dot layout, SVG/PNG output), which
# dpkg-shlibdeps cannot see: libgvc6 has them.
# GLPK is loaded with dlopen by the exact MAP (engine/infer/glpk_api.cpp), so dpkg-shlibdeps does
# not see it either: its package is named after its soname (libglpk.so.40 -> libglpk40).
string(REGEX REPLACE "^lib(.+)\\.so\\.([0-9]+)$" "lib\\1\\2" _glpk_package "${KSMC_GLPK_SONAME}")
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libgvc6, ${_glpk_package}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_STRIP_FILES ON)
include(CPack)
