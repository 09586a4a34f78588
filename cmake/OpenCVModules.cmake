# Debian ships OpenCV's CMake package only in libopencv-dev, which drags in VTK, Qt and GTK.
# We install the four module packages we use and make imported targets for them here.
# Installed as semexOpenCVModules.cmake, semexConfig.cmake includes it for its consumers.
if(TARGET semex_opencv_core)
  return()
endif()
find_path(SEMEX_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc imgcodecs dnn)
  find_library(SEMEX_OPENCV_${module}_LIBRARY NAMES opencv_${module} REQUIRED)
  add_library(semex_opencv_${module} UNKNOWN IMPORTED)
  set_target_properties(semex_opencv_${module} PROPERTIES
    IMPORTED_LOCATION "${SEMEX_OPENCV_${module}_LIBRARY}"
    INTERFACE_INCLUDE_DIRECTORIES "${SEMEX_OPENCV_INCLUDE_DIR}")
endforeach()
message(STATUS "OpenCV modules from ${SEMEX_OPENCV_INCLUDE_DIR}")
