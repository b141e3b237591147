# A project of someone else's, built against an installed Raio (tests/consumer/run.sh): only
# what `cmake --install` put in the prefix is used.
cmake_minimum_required(VERSION 3.25)
project(raio_consumer LANGUAGES CXX)
find_package(Raio 0.1 CONFIG REQUIRED)
message(STATUS "Raio ${Raio_VERSION}, Vulkan backend: ${Raio_HAS_VULKAN}")
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE Raio::engine Raio::cpu Raio::scenes)
if(Raio_HAS_VULKAN)
  target_link_libraries(consumer PRIVATE Raio::vulkan)
  target_compile_definitions(consumer PRIVATE CONSUMER_HAS_VULKAN=1)
endif()
