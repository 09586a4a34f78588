# Installation, the exported package (find_package(semex) in another project) and the Debian
# package (cpack -G DEB). Layout under the prefix:
#   bin/semex                      the CLI
#   lib/libsemex_*.a               the libraries (static: a consumer links no semex .so)
#   include/semex/                 the public headers (semex/..., and pipeline/, profiling/
#                                  with their in-tree include paths under include/semex/)
#   share/semex/{config,models}    the data directory the binary finds beside itself
#   lib/cmake/semex/               semexConfig.cmake, its version file and the targets
include(CMakePackageConfigHelpers)

set(SEMEX_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/semex)
set(SEMEX_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/semex)

get_property(SEMEX_LIBRARIES GLOBAL PROPERTY SEMEX_LIBRARIES)
install(TARGETS ${SEMEX_LIBRARIES} EXPORT semexTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS semex RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/semex DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/pipeline DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semex
        FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/profiling/recorder ${PROJECT_SOURCE_DIR}/profiling/report
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/semex/profiling FILES_MATCHING PATTERN "*.hpp")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/config DESTINATION ${SEMEX_INSTALL_DATADIR})
# The model, its sidecars and its card; the training logs stay in the source tree.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models DESTINATION ${SEMEX_INSTALL_DATADIR}
        FILES_MATCHING PATTERN "*.onnx" PATTERN "*.json" PATTERN "*.md")

install(EXPORT semexTargets NAMESPACE semex:: DESTINATION ${SEMEX_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/semexConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/semexConfig.cmake
                              INSTALL_DESTINATION ${SEMEX_INSTALL_CMAKEDIR}
                              PATH_VARS SEMEX_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/semexConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/semexConfig.cmake ${PROJECT_BINARY_DIR}/semexConfigVersion.cmake
        DESTINATION ${SEMEX_INSTALL_CMAKEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/cmake/OpenCVModules.cmake DESTINATION ${SEMEX_INSTALL_CMAKEDIR}
        RENAME semexOpenCVModules.cmake)

# Debian package: dpkg-shlibdeps derives the dependencies from the shared libraries the binary
# links (libopencv-core406, libtbb12, libyaml-cpp0.7, ...: runtime packages, no -dev ones).
# A project that builds against the installed headers and libraries needs the -dev packages
# tools/setup lists, as any C++ library's consumer does.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME semex)
set(CPACK_PACKAGE_VENDOR semex)
set(CPACK_PACKAGE_CONTACT "semex maintainers <semex@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Onboard runtime for semantic drone exploration: simulator, segmentation, OctoMap fusion, next-best-view planner")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
include(CPack)
