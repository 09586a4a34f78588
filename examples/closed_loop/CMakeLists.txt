# A project of its own that uses an installed semex: configure it with
#   cmake -S examples/closed_loop -B build-closed-loop -DCMAKE_PREFIX_PATH=<semex prefix>
cmake_minimum_required(VERSION 3.25)
project(semex_closed_loop LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(semex 0.1 REQUIRED)
find_package(Threads REQUIRED)

add_executable(closed_loop main.cpp)
# semex::runtime is the onboard closed loop; semex::mission only for the configuration loader
# and, standing in for a real camera, the simulator's renderer.
target_link_libraries(closed_loop PRIVATE semex::runtime semex::mission Threads::Threads)
target_compile_definitions(closed_loop PRIVATE
  SEMEX_EXAMPLE_CONFIG="${semex_DATA_DIR}/config/default.yaml")
