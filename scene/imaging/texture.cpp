#include "scene/imaging/texture.hpp"

#include <algorithm>
#include <array>
#include <opencv2/imgproc.hpp>
#include <string>

namespace ksmc::scene {
namespace {

cv::Scalar random_colour(cv::RNG& rng) {
  return {static_cast<double>(rng.uniform(0, 256)), static_cast<double>(rng.uniform(0, 256)),
          static_cast<double>(rng.uniform(0, 256))};
}

cv::Point random_point(cv::RNG& rng, int w, int h) {
  return {rng.uniform(0, w), rng.uniform(0, h)};
}

void gradient(cv::Mat& img, const cv::Scalar& a, const cv::Scalar& b) {
  for (int y = 0; y < img.rows; ++y) {
    const double f = img.rows > 1 ? static_cast<double>(y) / (img.rows - 1) : 0.0;
    img.row(y).setTo(a * (1 - f) + b * f);
  }
}

}  // namespace

cv::Mat procedural_texture(std::uint64_t seed, int width, int height) {
  cv::RNG rng(seed * 0x9E3779B97F4A7C15ULL + 1);
  cv::Mat img(height, width, CV_8UC3);
  gradient(img, random_colour(rng), random_colour(rng));
  // Shapes of 6..24 pixels radius (at the default 1 px/mm: 6..24 mm, so that they stay SIFT
  // blobs and corners in a 640 x 480 view from a metre away), filled and outlined in black or
  // white for contrast.
  const int shapes = std::max(12, width * height / 700);
  for (int i = 0; i < shapes; ++i) {
    const cv::Scalar c = random_colour(rng);
    const cv::Scalar edge =
        rng.uniform(0, 2) == 0 ? cv::Scalar(20, 20, 20) : cv::Scalar(235, 235, 235);
    const cv::Point p = random_point(rng, width, height);
    const int r = rng.uniform(6, 25);
    switch (rng.uniform(0, 5)) {
      case 0: {
        const cv::Point q = p + cv::Point(rng.uniform(-2 * r, 2 * r), rng.uniform(-2 * r, 2 * r));
        cv::rectangle(img, p, q, c, cv::FILLED, cv::LINE_AA);
        cv::rectangle(img, p, q, edge, 2, cv::LINE_AA);
        break;
      }
      case 1:
        cv::circle(img, p, r, c, cv::FILLED, cv::LINE_AA);
        cv::circle(img, p, r, edge, 2, cv::LINE_AA);
        break;
      case 2: {
        const cv::Size axes(r, r / 2 + 2);
        const double angle = rng.uniform(0.0, 180.0);
        cv::ellipse(img, p, axes, angle, 0, 360, c, cv::FILLED, cv::LINE_AA);
        cv::ellipse(img, p, axes, angle, 0, 360, edge, 2, cv::LINE_AA);
        break;
      }
      case 3: {
        std::vector<cv::Point> poly;
        for (int k = 0; k < 3 + rng.uniform(0, 3); ++k)
          poly.push_back(p + cv::Point(rng.uniform(-2 * r, 2 * r), rng.uniform(-2 * r, 2 * r)));
        cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, c, cv::LINE_AA);
        cv::polylines(img, poly, true, edge, 2, cv::LINE_AA);
        break;
      }
      default: {
        std::string word;
        for (int k = 0; k < 1 + rng.uniform(0, 3); ++k)
          word += static_cast<char>('A' + rng.uniform(0, 26));
        cv::putText(img, word, p, rng.uniform(0, 8), r / 12.0, edge, 3, cv::LINE_AA);
        cv::putText(img, word, p, rng.uniform(0, 8), r / 12.0, c, 2, cv::LINE_AA);
      }
    }
  }
  return img;
}

cv::Mat procedural_backdrop(std::uint64_t seed, int width, int height, const cv::Scalar& base) {
  cv::RNG rng(seed * 0xD1B54A32D192ED03ULL + 7);
  cv::Mat img(height, width, CV_8UC3);
  gradient(img, base * 0.85, base * 1.1);
  const int blobs = std::max(10, width * height / 4000);
  for (int i = 0; i < blobs; ++i) {
    const cv::Scalar shift(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-30, 30));
    cv::circle(img, random_point(rng, width, height), rng.uniform(4, 30), base + shift, cv::FILLED,
               cv::LINE_AA);
  }
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

cv::Mat procedural_cloth(std::uint64_t seed, int width, int height) {
  cv::RNG rng(seed * 0xA24BAED4963EE407ULL + 11);
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(110, 140, 165));
  const std::array<cv::Scalar, 4> palette{cv::Scalar(60, 80, 120), cv::Scalar(180, 200, 215),
                                          cv::Scalar(90, 120, 90), cv::Scalar(140, 100, 80)};
  for (int i = 0; i < width * height / 1500; ++i) {
    const cv::Scalar& c = palette[static_cast<std::size_t>(rng.uniform(0, 4))];
    const cv::Point p = random_point(rng, width, height);
    if (rng.uniform(0, 3) == 0)
      cv::line(img, p, p + cv::Point(rng.uniform(-20, 20), rng.uniform(-20, 20)), c, 2,
               cv::LINE_AA);
    else
      cv::circle(img, p, rng.uniform(3, 9), c, cv::FILLED, cv::LINE_AA);
  }
  return img;
}

}  // namespace ksmc::scene
