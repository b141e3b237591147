# raio_app_docs(TARGET COMMANDS cmd... | NO_COMMANDS): after TARGET is built, its bash and zsh
# completion (from its own option definitions, apps/common/completion.h) and man pages (help2man
# over its --help, one page per command as git does: raio.1, raio-render.1, ...) are written into
# the build tree in the installed layout (build/apps/share/...) and installed from there.
find_program(HELP2MAN help2man)
if(NOT HELP2MAN)
  message(STATUS "help2man not found: no man pages (tools/dev.sh installs it)")
endif()
set(RAIO_SHARE_BUILD_DIR ${CMAKE_CURRENT_BINARY_DIR}/share)

function(raio_app_docs target)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_COMMANDS" "DESCRIPTION" "COMMANDS")
  set(share ${RAIO_SHARE_BUILD_DIR})
  set(bash ${share}/bash-completion/completions/${target})
  set(zsh ${share}/zsh/site-functions/_${target})
  if(arg_NO_COMMANDS)
    set(how --completion)
  else()
    set(how completion)
  endif()
  set(exe $<TARGET_FILE:${target}>)
  # A sanitized build runs its own programs here: their exit must not depend on leak reports
  # (the test jobs check those).
  set(env ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0)
  set(outputs ${bash} ${zsh})
  set(commands
    COMMAND ${CMAKE_COMMAND} -E make_directory ${share}/bash-completion/completions ${share}/zsh/site-functions
    COMMAND ${env} sh -c "\"$1\" ${how} bash > \"$2\" && \"$1\" ${how} zsh > \"$3\"" sh ${exe} ${bash} ${zsh})
  if(HELP2MAN)
    set(man ${share}/man/man1)
    list(APPEND commands COMMAND ${CMAKE_COMMAND} -E make_directory ${man})
    # --version-string: the page must not depend on the devices of the machine that built it.
    list(APPEND commands COMMAND ${env} ${HELP2MAN} --no-info --version-string=${PROJECT_VERSION}
         "--name=${arg_DESCRIPTION}" --output=${man}/${target}.1 ${exe})
    list(APPEND outputs ${man}/${target}.1)
    foreach(cmd IN LISTS arg_COMMANDS)
      list(APPEND commands COMMAND ${env} ${HELP2MAN} --no-info --version-string=${PROJECT_VERSION}
           "--name=${target} ${cmd}" "--help-option=${cmd} --help" --output=${man}/${target}-${cmd}.1 ${exe})
      list(APPEND outputs ${man}/${target}-${cmd}.1)
    endforeach()
    install(DIRECTORY ${man}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "${target}*.1")
  endif()
  add_custom_command(OUTPUT ${outputs} ${commands} DEPENDS ${target} COMMENT "${target}: completion and man pages" VERBATIM)
  add_custom_target(${target}_docs ALL DEPENDS ${outputs})
  install(FILES ${bash} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
  install(FILES ${zsh} DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)
endfunction()
