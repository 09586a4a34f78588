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
# nlohmann-json) is parsed and instantiated once per batch instead of once per file. Measured
# on two cores: the ASan+UBSan build (GCC) 995 s instead of about 1640 s file by file, the
# TSan build (clang) 348 s instead of 861 s. It requires that names at file scope (anonymous
# namespaces included) are unique within a target: a clash is a compile error.
# -DCMAKE_UNITY_BUILD=OFF compiles file by file (quicker rebuilds after a one-file change).
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)

option(SEMEX_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SEMEX_BUILD_BENCHMARKS "Build the profiling/ benchmarks" ON)
set(SEMEX_SANITIZE "" CACHE STRING "Sanitizers to build with: '', 'address,undefined' or 'thread'")

# Sanitizer builds: configure with -DCMAKE_BUILD_TYPE=Sanitize. Under ASan+UBSan a file at
# -O1 -g1 compiles in about half the time of -O2 -g (three files measured); -g1 keeps the line
# tables the reports' stack traces need.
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

# Core library: every area of src/. Sources are globbed per area so a new file in an area
# needs no CMake edit; CONFIGURE_DEPENDS re-globs on each build.
file(GLOB_RECURSE SEMEX_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(semex_core ${SEMEX_CORE_SOURCES})
target_include_directories(semex_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(semex_core PRIVATE ${SEMEX_WARNINGS})
# OctoMap's imported targets: their headers warn under -Wpedantic, and the includes of an
# imported target are SYSTEM, so our warnings stay about our code only.
target_link_libraries(semex_core
  PUBLIC Eigen3::Eigen semex_opencv_core semex_opencv_imgproc semex_opencv_imgcodecs semex_opencv_dnn
         yaml-cpp spdlog::spdlog TBB::tbb Threads::Threads octomap octomath
  PRIVATE nlohmann_json::nlohmann_json)

# Latency recorder, histograms, Chrome traces (DESIGN §6): the runtime records through it, so
# it is built with or without the benchmarks.
add_subdirectory(profiling/recorder)

# Runtime library: the commands and (later) stage threads and queues; the CLI is a thin main.
file(GLOB_RECURSE SEMEX_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline/*.cpp)
list(FILTER SEMEX_PIPELINE_SOURCES EXCLUDE REGEX "pipeline/app/main\\.cpp$")
add_library(semex_pipeline ${SEMEX_PIPELINE_SOURCES})
# Installed, these headers keep their "pipeline/..." include paths under include/semex/.
target_include_directories(semex_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/semex>)
target_compile_options(semex_pipeline PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex_pipeline PUBLIC semex_core semex_profiling CLI11::CLI11
                                            nlohmann_json::nlohmann_json)

add_executable(semex pipeline/app/main.cpp)
target_compile_options(semex PRIVATE ${SEMEX_WARNINGS})
target_link_libraries(semex PRIVATE semex_pipeline)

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
