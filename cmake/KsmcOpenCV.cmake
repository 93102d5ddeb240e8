# The three OpenCV modules ksmc-scene uses (core, imgproc, calib3d) as imported targets
# opencv_core, opencv_imgproc, opencv_calib3d. With Debian's libopencv-dev installed, its
# OpenCVConfig.cmake provides them; without it (the main job installs only
# libopencv-{core,imgproc,calib3d}-dev, scripts/setup.sh) they are found by hand, so the build
# does not need the whole OpenCV (VTK, GDAL, Qt, ...).
find_package(OpenCV 4 QUIET CONFIG COMPONENTS core imgproc calib3d)
if(OpenCV_FOUND)
  message(STATUS "OpenCV ${OpenCV_VERSION} (OpenCVConfig.cmake): core imgproc calib3d")
  return()
endif()
find_path(KSMC_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module core imgproc calib3d)
  find_library(KSMC_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(opencv_${module} SHARED IMPORTED)
  set_target_properties(opencv_${module} PROPERTIES
    IMPORTED_LOCATION ${KSMC_OPENCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${KSMC_OPENCV_INCLUDE_DIR})
endforeach()
target_link_libraries(opencv_imgproc INTERFACE opencv_core)
target_link_libraries(opencv_calib3d INTERFACE opencv_imgproc opencv_core)
message(STATUS "OpenCV (found by hand): ${KSMC_OPENCV_core_LIBRARY} and imgproc, calib3d")
