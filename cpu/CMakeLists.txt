file(GLOB RAIO_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_cpu STATIC ${RAIO_CPU_SOURCES})
# Never a unity build (CI's CMAKE_UNITY_BUILD): the per-ISA files' target pragmas would reach the
# files concatenated after them, and their SIMD policies are meant to be one copy per file.
set_target_properties(raio_cpu PROPERTIES UNITY_BUILD OFF)
target_include_directories(raio_cpu PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
target_link_libraries(raio_cpu PUBLIC raio_engine TBB::tbb)
