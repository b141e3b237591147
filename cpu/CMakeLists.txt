file(GLOB RAIO_CPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_cpu STATIC ${RAIO_CPU_SOURCES})
target_include_directories(raio_cpu PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>)
target_link_libraries(raio_cpu PUBLIC raio_engine TBB::tbb)
