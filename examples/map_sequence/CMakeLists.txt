# A project of its own that uses an installed semex: configure it with
#   cmake -S examples/map_sequence -B build-example -DCMAKE_PREFIX_PATH=<semex prefix>
cmake_minimum_required(VERSION 3.25)
project(semex_map_sequence LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(semex 0.1 REQUIRED)

add_executable(map_sequence main.cpp)
target_link_libraries(map_sequence PRIVATE semex::mission)
# The installed configuration, as the default of --config.
target_compile_definitions(map_sequence PRIVATE
  SEMEX_EXAMPLE_CONFIG="${semex_DATA_DIR}/config/default.yaml")
