# Run at build time (not configure time) so the binaries name the commit they were built from
# (`raio --version`, EXR metadata; raio-farm compares the version line between client and
# workers). The header is rewritten only when the revision changes, so an unchanged tree
# rebuilds nothing. In: SOURCE_DIR, OUT. Without git (a source tarball): "unknown".
execute_process(COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12 --exclude=*
                OUTPUT_VARIABLE rev OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR rev STREQUAL "")
  set(rev "unknown")
endif()
set(text "#define RAIO_GIT_REVISION \"${rev}\"\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
