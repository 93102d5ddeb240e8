#pragma once
/// Image files for scene/imaging without OpenCV's imgcodecs (which pulls in GDAL and more,
/// docs/startup.md): 8-bit colour PNG/JPEG read with stb_image, written with stb_image_write;
/// 16-bit single-channel PNG (depth images) read with stb_image and written with libpng.

#include <opencv2/core/mat.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace ksmc::scene {

/// Every failure of scene/imaging (files, formats, images): the message names the file or item.
class ImagingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Reads an image as 8-bit BGR. Throws ImagingError naming the file.
[[nodiscard]] cv::Mat read_colour_image(const std::string& path);
/// Reads a 16-bit single-channel PNG (CV_16UC1). Throws ImagingError naming the file (also when
/// it is not 16-bit grey).
[[nodiscard]] cv::Mat read_depth_image(const std::string& path);

/// PNG bytes of an 8-bit BGR or grey image. Throws ImagingError.
[[nodiscard]] std::vector<unsigned char> encode_colour_png(const cv::Mat& bgr);
/// Decodes PNG (or JPEG) bytes as 8-bit BGR; `what` names them in the error.
[[nodiscard]] cv::Mat decode_colour_image(const std::vector<unsigned char>& bytes,
                                          const std::string& what);
/// PNG bytes of a CV_16UC1 image. Throws ImagingError.
[[nodiscard]] std::vector<unsigned char> encode_depth_png(const cv::Mat& depth);

}  // namespace ksmc::scene
