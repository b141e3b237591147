# The Python module's tests: pytest under the Python the module was built for (Debian's, with
# NumPy and OpenImageIO), one CTest case per module, the module found through PYTHONPATH.
if(NOT TARGET raio_python)
  return()
endif()
set(python_env "PYTHONPATH=$<TARGET_FILE_DIR:raio_python>" "RAIO_EXE=$<TARGET_FILE:raio>"
    "RAIO_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1")
foreach(mod test_cli_parity test_reuse test_errors test_gil)
  add_test(NAME python.${mod}
           COMMAND ${RAIO_PYTHON_MODULE_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${mod}.py)
  set_tests_properties(python.${mod} PROPERTIES LABELS python TIMEOUT 600 ENVIRONMENT "${python_env}")
endforeach()
# Started first: these run for tens of seconds (lavapipe compiles each kernel per process).
set_tests_properties(python.test_cli_parity PROPERTIES COST 50)
