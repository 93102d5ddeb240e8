#pragma once
/// Images to and from files without OpenCV's imgcodecs (which pulls in GDAL, HDF5, poppler and
/// more, docs/startup.md): stb_image reads PNG, JPEG, BMP, TGA; stb_image_write writes PNG
/// (Debian's libstb).

#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace ksmc::scene {

/// An 8-bit BGR (or grey, or BGRA) image as PNG bytes. Empty on failure.
[[nodiscard]] std::vector<unsigned char> encode_png(const cv::Mat& image);

/// Reads an image file as 8-bit BGR (OpenCV's channel order). Empty when the file cannot be
/// read or decoded; `error` then says why.
[[nodiscard]] cv::Mat read_bgr_image(const std::string& path, std::string& error);

}  // namespace ksmc::scene
