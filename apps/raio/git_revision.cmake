# Run at build time (not configure time) so `raio --version` names the commit the binary was
# built from: raio-farm refuses workers whose version line differs from the client's. The
# header is rewritten only when the revision changes, so an unchanged tree rebuilds nothing.
# In: SOURCE_DIR, OUT. Without git (a source tarball) the revision is "unknown".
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
