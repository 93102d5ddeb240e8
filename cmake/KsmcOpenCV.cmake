# The OpenCV modules ksmc uses as imported targets: opencv_core and opencv_imgproc (the picture
# module's drawing, scene/render), and opencv_calib3d only with the tests (camera_test compares
# the projection with cv::projectPoints). With Debian's libopencv-dev installed, its
# OpenCVConfig.cmake provides them; without it (the main job installs only
# libopencv-{core,imgproc}-dev, scripts/setup.sh) they are found by hand, so the build does not
# need the whole OpenCV (VTK, GDAL, Qt, ...).
# scene/imaging (`scene model/render/detect`, ksmc-scene-imaging) adds features2d (SIFT), flann
# (matching) and calib3d (triangulation).
set(_ksmc_opencv_modules core imgproc flann features2d calib3d)
find_package(OpenCV 4 QUIET CONFIG COMPONENTS ${_ksmc_opencv_modules})
if(OpenCV_FOUND)
  message(STATUS "OpenCV ${OpenCV_VERSION} (OpenCVConfig.cmake): ${_ksmc_opencv_modules}")
  return()
endif()
find_path(KSMC_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module ${_ksmc_opencv_modules})
  find_library(KSMC_OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  add_library(opencv_${module} SHARED IMPORTED)
  set_target_properties(opencv_${module} PROPERTIES
    IMPORTED_LOCATION ${KSMC_OPENCV_${module}_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${KSMC_OPENCV_INCLUDE_DIR})
endforeach()
target_link_libraries(opencv_imgproc INTERFACE opencv_core)
target_link_libraries(opencv_flann INTERFACE opencv_core)
target_link_libraries(opencv_features2d INTERFACE opencv_flann opencv_imgproc opencv_core)
target_link_libraries(opencv_calib3d INTERFACE opencv_features2d opencv_imgproc opencv_core)
message(STATUS "OpenCV (found by hand): ${KSMC_OPENCV_core_LIBRARY} and ${_ksmc_opencv_modules}")
