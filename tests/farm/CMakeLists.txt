# raio-farm's tests: pytest under the Python raio-farm's launcher runs (Debian's, with Dask and
# OpenImageIO), one CTest case per module. test_farm starts a LocalCluster of 2 worker
# processes; its workers get no PYTHONPATH, so the task code must travel with the tasks.
set(farm_env "RAIO_EXE=$<TARGET_FILE:raio>" "RAIO_FARM=${CMAKE_BINARY_DIR}/apps/raio-farm/raio-farm"
    "PYTHONDONTWRITEBYTECODE=1")
# The sanitizer job runs the modules that exercise raio's own code (crops, the crop stream, bad
# input); the cluster module is Dask's and the timing of killed workers, not raio's memory.
set(farm_modules test_crop test_farm_errors)
if(NOT RAIO_SANITIZE)
  list(APPEND farm_modules test_farm)
endif()
foreach(mod ${farm_modules})
  add_test(NAME farm.${mod}
           COMMAND ${RAIO_FARM_PYTHON_RESOLVED} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${mod}.py)
  set(env ${farm_env})
  if(mod STREQUAL "test_farm_errors")
    list(APPEND env "PYTHONPATH=${CMAKE_SOURCE_DIR}/apps/raio-farm")  # it reads raio-farm's option table
  endif()
  # COST: each module runs for a minute or more; started first, it overlaps the short cases
  # instead of running alone after them.
  set_tests_properties(farm.${mod} PROPERTIES LABELS farm TIMEOUT 600 COST 100 ENVIRONMENT "${env}")
endforeach()
if(TARGET raio AND NOT RAIO_SANITIZE)
  # The cluster's timing-sensitive cases (a worker killed mid-frame) run alone.
  set_tests_properties(farm.test_farm PROPERTIES RUN_SERIAL TRUE)
endif()
