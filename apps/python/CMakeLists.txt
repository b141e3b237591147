# The Python module `raio` (pybind11): build/apps/python/raio.cpython-*.so, importable with
# PYTHONPATH=build/apps/python. Built for the Python the farm and the tests run with (Debian's
# /usr/bin/python3, which has NumPy; RAIO_FARM_PYTHON overrides), not whichever python3 comes
# first in PATH (a pyenv one would get a module its numpy may not match).
#
# Not in sanitizer or fuzzing builds: an instrumented extension loads only into a python
# started with the sanitizer runtime preloaded (LD_PRELOAD=libasan.so ...), which no test or
# user does; the module's C++ is the engine's, which the sanitizer job tests through raio.
if(RAIO_SANITIZE OR RAIO_FUZZ)
  message(STATUS "Python module: skipped in sanitizer and fuzzing builds")
  return()
endif()
if(NOT Python_EXECUTABLE)
  set(Python_EXECUTABLE ${RAIO_FARM_PYTHON_RESOLVED})
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
# pybind11's own search for Python would take PATH's python3: hand it the one found above.
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module: skipped (needs python3-dev and python3-pybind11; tools/dev.sh installs them)")
  return()
endif()
set(RAIO_PYTHON_MODULE_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "The Python the module is built for")

file(GLOB RAIO_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NO_EXTRAS: no link-time optimisation of the module (pybind11's default): it relinks the
# engine's archives under LTO serially, a minute of CI's build for a module that only calls them.
pybind11_add_module(raio_python MODULE NO_EXTRAS ${RAIO_PYTHON_SOURCES})
# `import raio`; the target cannot be called raio (the executable is).
set_target_properties(raio_python PROPERTIES OUTPUT_NAME raio)
target_include_directories(raio_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# A shared object links only position-independent code. The top CMakeLists makes every library
# so (they are installed for other projects too); the module says what it needs itself.
set(raio_python_libraries raio_app_common raio_engine raio_cpu raio_scenes raio_kernels)
if(TARGET raio_vulkan)
  list(APPEND raio_python_libraries raio_vulkan)
endif()
set_target_properties(${raio_python_libraries} PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(raio_python PRIVATE ${raio_python_libraries} nlohmann_json::nlohmann_json)

# `cmake --install`: into P/lib/pythonX.Y/site-packages (PYTHONPATH names it; a venv or a
# system prefix may want another place: RAIO_PYTHON_INSTALL_DIR, relative to the prefix).
set(RAIO_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
    CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS raio_python LIBRARY DESTINATION ${RAIO_PYTHON_INSTALL_DIR})
