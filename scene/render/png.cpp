#include "scene/render/png.hpp"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <memory>
#include <opencv2/imgproc.hpp>

namespace ksmc::scene {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

std::vector<unsigned char> encode_png(const cv::Mat& image) {
  if (image.empty() || image.depth() != CV_8U) return {};
  cv::Mat rgb;
  switch (image.channels()) {
    case 1:
      rgb = image;
      break;
    case 3:
      cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
      break;
    case 4:
      cv::cvtColor(image, rgb, cv::COLOR_BGRA2RGBA);
      break;
    default:
      return {};
  }
  if (!rgb.isContinuous()) rgb = rgb.clone();
  std::vector<unsigned char> png;
  const int stride = static_cast<int>(rgb.step[0]);
  if (stbi_write_png_to_func(append_bytes, &png, rgb.cols, rgb.rows, rgb.channels(), rgb.data,
                             stride) == 0)
    return {};
  return png;
}

cv::Mat read_bgr_image(const std::string& path, std::string& error) {
  int width = 0, height = 0, channels = 0;
  std::unique_ptr<unsigned char, void (*)(void*)> pixels(
      stbi_load(path.c_str(), &width, &height, &channels, 3), stbi_image_free);
  if (!pixels) {
    const char* why = stbi_failure_reason();
    error = why != nullptr ? why : "cannot decode";
    return {};
  }
  const cv::Mat rgb(height, width, CV_8UC3, pixels.get());
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);  // copies out of the stb buffer
  return bgr;
}

}  // namespace ksmc::scene
