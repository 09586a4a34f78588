find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per area keeps link times down; each file under unit/<area>/ joins it.
function(semex_add_test_area area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    return()
  endif()
  string(REPLACE "/" "_" name ${area})
  add_executable(semex_test_${name} ${sources})
  target_compile_options(semex_test_${name} PRIVATE ${SEMEX_WARNINGS})
  if(SEMEX_SANITIZE)
    # The test code itself at -O0: under ASan+UBSan it compiles faster than at -O1, and the
    # code under test, in the libraries, keeps the build type's optimisation.
    target_compile_options(semex_test_${name} PRIVATE -O0)
  endif()
  target_include_directories(semex_test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(semex_test_${name} PRIVATE semex_cli GTest::gtest GTest::gtest_main)
  # The tests read the source tree's config/ and test data; nothing installed does.
  target_compile_definitions(semex_test_${name} PRIVATE
    SEMEX_CLI_PATH="$<TARGET_FILE:semex>" SEMEX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(semex_test_${name} semex)
  gtest_discover_tests(semex_test_${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${name})
endfunction()

foreach(area unit/core unit/sim unit/io unit/segmentation unit/projection unit/mapping unit/metrics
             unit/planning unit/pipeline unit/app integration stress)
  semex_add_test_area(${area})
endforeach()

# The installed package and a consumer built against it (tests/install/install_test.sh; most
# of its time compiles the examples). Not in the sanitizer builds: their libraries
# need the sanitizer runtime in every program that links them.
if(NOT SEMEX_SANITIZE)
  add_test(NAME install.consumer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 900)
endif()

# tools/check_layers: no layer includes one above it, and a copy of the tree with an upward
# include fails the check (tests/layers/layer_check_test.sh, a few seconds).
add_test(NAME layers.check
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/layer_check_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(layers.check PROPERTIES LABELS layers)

# tools/check_doc_links: every relative link of the README, the changelog, the model card and
# docs/ resolves, and a copy of the tree with a broken link added fails the check
# (tests/docs/doc_links_test.sh, a few seconds).
add_test(NAME docs.links
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docs/doc_links_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.links PROPERTIES LABELS docs)
