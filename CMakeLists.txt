cmake_minimum_required(VERSION 3.25)
project(semex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# Unity build by default: each target's sources compile in batches of 8 per translation unit,
# so the template code of the headers every file uses (GoogleTest, Eigen, CLI11, spdlog,
# nlohmann-json) is parsed and instantiated once per batch instead of once per file (the
# sanitizer builds take about half the time; docs/development.md has the figures). It requires
# that names at file scope (anonymous namespaces included) are unique within a target: a clash
# is a compile error.
# -DCMAKE_UNITY_BUILD=OFF compiles file by file (quicker rebuilds after a one-file change).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

option(SEMEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMEX_BUILD_BENCHMARKS "Build the profiling/ benchmarks" ON)
set(SEMEX_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

# Sanitizer builds: configure with -DCMAKE_BUILD_TYPE=Sanitize. -O1 -g1 compiles much faster
# than -O2 -g under ASan+UBSan (docs/development.md); -g1 keeps the line tables the reports'
# stack traces need.
set(CMAKE_CXX_FLAGS_SANITIZE "-O1 -g1 -DNDEBUG")
if(SEMEX_SANITIZE)
  add_compile_options(-fsanitize=${SEMEX_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SEMEX_SANITIZE})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(octomap REQUIRED)
include(OpenCVModules)

set(SEMEX_WARNINGS -Wall -Wextra -Wpedantic)
# __FILE__ (in OpenCV's CV_Assert messages, say) names files relative to the source tree, so
# no source path is compiled into what is installed.
add_compile_options(-fmacro-prefix-map=${PROJECT_SOURCE_DIR}/=)
# Nothing reads errno after a math call; without it sqrt/exp/log inline to single
# instructions instead of calls that check for domain errors (renderer hot path).
add_compile_options(-fno-math-errno)

include(GNUInstallDirs)

# One library per area, each linking what its own sources use (PUBLIC when its headers need
# it too). The link graph is the layering tools/check_layers enforces on the includes, lowest
# first: core; io, sim, segmentation, projection; mapping; metrics, planning; profiling;
# runtime (the stage threads, queues, frame sources and the onboard closed loop: no
# simulator); faults; mission (the simulated missions, sequential and threaded, AppConfig); cli. Sources are globbed per
# area, so a new file in an area needs no CMake edit; CONFIGURE_DEPENDS re-globs on each build.
# In the build tree every target is also known as semex::<area>, as find_package(semex) names it.
function(semex_add_library area)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  add_library(semex_${area} ${ARG_SOURCES})
  add_library(semex::${area} ALIAS semex_${area})
  set_target_properties(semex_${area} PROPERTIES EXPORT_NAME ${area})
  # include/ holds the areas' headers (semex/...), the source root the runtime's (pipeline/...
  # and profiling/...); installed, both are under include/ and include/semex/.
  target_include_directories(semex_${area} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/semex>)
  target_compile_options(semex_${area} PRIVATE ${SEMEX_WARNINGS})
  target_link_libraries(semex_${area} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  set_property(GLOBAL APPEND PROPERTY SEMEX_LIBRARIES semex_${area})
endfunction()

function(semex_area_sources var dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
  set(${var} ${sources} PARENT_SCOPE)
endfunction()

foreach(area core io sim segmentation projection mapping metrics planning)
  semex_area_sources(SEMEX_${area}_SOURCES src/${area})
endforeach()

semex_add_library(core SOURCES ${SEMEX_core_SOURCES}
  PUBLIC Eigen3::Eigen semex_opencv_core yaml-cpp)
semex_add_library(io SOURCES ${SEMEX_io_SOURCES}
  PUBLIC semex_core
  PRIVATE semex_opencv_imgproc semex_opencv_imgcodecs nlohmann_json::nlohmann_json spdlog::spdlog)
semex_add_library(sim SOURCES ${SEMEX_sim_SOURCES}
  PUBLIC semex_core
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog TBB::tbb)
semex_add_library(segmentation SOURCES ${SEMEX_segmentation_SOURCES}
  PUBLIC semex_core semex_opencv_dnn
  PRIVATE semex_opencv_imgproc nlohmann_json::nlohmann_json)
semex_add_library(projection SOURCES ${SEMEX_projection_SOURCES}
  PUBLIC semex_core
  PRIVATE TBB::tbb)
# OctoMap's imported targets: their headers warn under -Wpedantic, and the includes of an
# imported target are SYSTEM, so our warnings stay about our code only.
semex_add_library(mapping SOURCES ${SEMEX_mapping_SOURCES}
  PUBLIC semex_projection octomap octomath
  PRIVATE semex_io nlohmann_json::nlohmann_json TBB::tbb)
semex_add_library(metrics SOURCES ${SEMEX_metrics_SOURCES}
  PUBLIC semex_mapping semex_sim nlohmann_json::nlohmann_json)
semex_add_library(planning SOURCES ${SEMEX_planning_SOURCES}
  PUBLIC semex_mapping
  PRIVATE TBB::tbb)

# Latency recorder, histograms, Chrome traces, the profile report: the runtime
# records through it, so it is built with or without the benchmarks.
semex_add_library(profiling
  SOURCES ${PROJECT_SOURCE_DIR}/profiling/recorder/latency_histogram.cpp
          ${PROJECT_SOURCE_DIR}/profiling/recorder/stage_recorder.cpp
          ${PROJECT_SOURCE_DIR}/profiling/recorder/chrome_trace.cpp
          ${PROJECT_SOURCE_DIR}/profiling/recorder/thread_cpu.cpp
          ${PROJECT_SOURCE_DIR}/profiling/recorder/machine_load.cpp
          ${PROJECT_SOURCE_DIR}/profiling/report/profile_report.cpp
  PUBLIC semex_core nlohmann_json::nlohmann_json
  PRIVATE semex_io)

# pipeline/: the runtime (the onboard closed loop included) is every file at its top but the
# simulated missions'; simulation/ and those files make the mission; faults/ and stress/ the fault injection; app/ the CLI.
set(SEMEX_MISSION_TOP_SOURCES ${PROJECT_SOURCE_DIR}/pipeline/exploration_mission.cpp
    ${PROJECT_SOURCE_DIR}/pipeline/mission_ground_truth.cpp ${PROJECT_SOURCE_DIR}/pipeline/app_config.cpp)
file(GLOB SEMEX_RUNTIME_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipeline/*.cpp)
list(REMOVE_ITEM SEMEX_RUNTIME_SOURCES ${SEMEX_MISSION_TOP_SOURCES})
semex_add_library(runtime SOURCES ${SEMEX_RUNTIME_SOURCES}
  PUBLIC semex_io semex_segmentation semex_mapping semex_planning semex_profiling
         nlohmann_json::nlohmann_json TBB::tbb Threads::Threads
  PRIVATE semex_opencv_imgproc spdlog::spdlog)
file(GLOB SEMEX_FAULTS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipeline/faults/*.cpp
     ${PROJECT_SOURCE_DIR}/pipeline/stress/*.cpp)
semex_add_library(faults SOURCES ${SEMEX_FAULTS_SOURCES}
  PUBLIC semex_runtime
  PRIVATE semex_opencv_imgproc spdlog::spdlog)
semex_area_sources(SEMEX_SIMULATION_SOURCES pipeline/simulation)
semex_add_library(mission SOURCES ${SEMEX_MISSION_TOP_SOURCES} ${SEMEX_SIMULATION_SOURCES}
  PUBLIC semex_runtime semex_planning semex_metrics semex_sim TBB::tbb
  PRIVATE spdlog::spdlog)
file(GLOB SEMEX_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/pipeline/app/*.cpp)
list(REMOVE_ITEM SEMEX_CLI_SOURCES ${PROJECT_SOURCE_DIR}/pipeline/app/main.cpp)
semex_add_library(cli SOURCES ${SEMEX_CLI_SOURCES}
  PUBLIC semex_mission semex_faults CLI11::CLI11
  PRIVATE semex_opencv_imgproc semex_opencv_imgcodecs spdlog::spdlog TBB::tbb)

add_executable(semex pipeline/app/main.cpp)
target_compile_options(semex PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex PRIVATE semex_cli)

# The build tree mirrors the install layout's data directory (semex/core/data_directory.hpp):
# share/semex/config and share/semex/models link to the source tree's folders, so a binary in
# the build tree finds them as an installed one finds <prefix>/share/semex, and no source path
# is compiled into anything.
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/semex)
foreach(data config models)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${data} ${PROJECT_BINARY_DIR}/share/semex/${data} SYMBOLIC)
endforeach()

if(SEMEX_BUILD_BENCHMARKS)
  add_subdirectory(profiling)
endif()

if(SEMEX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/Install.cmake)
