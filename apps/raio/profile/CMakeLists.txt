# What only the profiler needs (raio profile, and the tests that check it): timing statistics
# and image error, the Chrome trace, the stability cases. Kept out of raio_engine so the
# installed library carries no profiler code.
file(GLOB RAIO_PROFILE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(raio_profile STATIC ${RAIO_PROFILE_SOURCES})
target_include_directories(raio_profile PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(raio_profile PUBLIC raio_engine nlohmann_json::nlohmann_json glm::glm)
