#include "scene/imaging/image_io.hpp"

#include <png.h>

#include <cstring>
#include <opencv2/imgproc.hpp>
#include <string>

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

namespace ksmc::scene {
namespace {

cv::Mat rgb_to_bgr(unsigned char* data, int w, int h, const std::string& what) {
  if (data == nullptr)
    throw ImagingError(what + ": cannot read the image: " + stbi_failure_reason());
  cv::Mat rgb(h, w, CV_8UC3, data);
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  stbi_image_free(data);
  return bgr;
}

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* p = static_cast<const unsigned char*>(data);
  out->insert(out->end(), p, p + size);
}

void png_append(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}

/// Images up to 64 megapixels (three times that in bytes, twice over while decoding): a header
/// that claims more is refused before anything is allocated.
constexpr long long kMaxPixels = 1LL << 26;

void check_size(int w, int h, const std::string& what) {
  if (static_cast<long long>(w) * h > kMaxPixels)
    throw ImagingError(what + ": the image is " + std::to_string(w) + " x " + std::to_string(h) +
                       " pixels, more than the 64 megapixels supported");
}

}  // namespace

cv::Mat read_colour_image(const std::string& path) {
  int w = 0, h = 0, n = 0;
  if (stbi_info(path.c_str(), &w, &h, &n) != 0) check_size(w, h, path);
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
  return rgb_to_bgr(data, w, h, path);
}

cv::Mat decode_colour_image(const std::vector<unsigned char>& bytes, const std::string& what) {
  int w = 0, h = 0, n = 0;
  const int size = static_cast<int>(bytes.size());
  if (stbi_info_from_memory(bytes.data(), size, &w, &h, &n) != 0) check_size(w, h, what);
  unsigned char* data = stbi_load_from_memory(bytes.data(), size, &w, &h, &n, 3);
  return rgb_to_bgr(data, w, h, what);
}

cv::Mat read_depth_image(const std::string& path) {
  if (stbi_is_16_bit(path.c_str()) == 0) {
    int w = 0, h = 0, n = 0;
    if (stbi_info(path.c_str(), &w, &h, &n) == 0)
      throw ImagingError(path + ": cannot read the image: " + stbi_failure_reason());
    throw ImagingError(path + ": a depth image must be a 16-bit grey PNG");
  }
  int w = 0, h = 0, n = 0;
  stbi_us* data = stbi_load_16(path.c_str(), &w, &h, &n, 1);
  if (data == nullptr)
    throw ImagingError(path + ": cannot read the image: " + stbi_failure_reason());
  if (n != 1) {
    stbi_image_free(data);
    throw ImagingError(path + ": a depth image must have one channel, it has " + std::to_string(n));
  }
  cv::Mat depth = cv::Mat(h, w, CV_16UC1, data).clone();
  stbi_image_free(data);
  return depth;
}

std::vector<unsigned char> encode_colour_png(const cv::Mat& bgr) {
  cv::Mat rgb;
  if (bgr.type() == CV_8UC3)
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  else if (bgr.type() == CV_8UC1)
    rgb = bgr.isContinuous() ? bgr : bgr.clone();
  else
    throw ImagingError("encode_colour_png: expected an 8-bit BGR or grey image");
  std::vector<unsigned char> out;
  if (stbi_write_png_to_func(append_bytes, &out, rgb.cols, rgb.rows, rgb.channels(), rgb.data,
                             static_cast<int>(rgb.step)) == 0)
    throw ImagingError("cannot encode a PNG image");
  return out;
}

std::vector<unsigned char> encode_depth_png(const cv::Mat& depth) {
  if (depth.type() != CV_16UC1) throw ImagingError("encode_depth_png: expected a CV_16UC1 image");
  std::vector<unsigned char> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw ImagingError("cannot encode a 16-bit PNG image (libpng)");
  }
  std::vector<unsigned char> row(static_cast<std::size_t>(depth.cols) * 2);
  if (setjmp(png_jmpbuf(png))) {  // NOLINT(cert-err52-cpp): libpng's error handling
    png_destroy_write_struct(&png, &info);
    throw ImagingError("cannot encode a 16-bit PNG image (libpng)");
  }
  png_set_write_fn(png, &out, png_append, nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(depth.cols),
               static_cast<png_uint_32>(depth.rows), 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < depth.rows; ++y) {
    const auto* src = depth.ptr<std::uint16_t>(y);
    for (int x = 0; x < depth.cols; ++x) {  // PNG stores 16-bit samples big-endian
      row[2 * x] = static_cast<unsigned char>(src[x] >> 8);
      row[2 * x + 1] = static_cast<unsigned char>(src[x] & 0xff);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

}  // namespace ksmc::scene
