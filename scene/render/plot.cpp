// Line plots with OpenCV (scene/render/plot.hpp).
#include "scene/render/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "scene/render/png.hpp"

namespace ksmc::scene {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrid(225, 225, 225), kWhite(255, 255, 255);
// Distinct colours (BGR), colour-blind friendly (Okabe-Ito).
const cv::Scalar kColours[] = {{178, 114, 0},  {0, 94, 213}, {115, 158, 0}, {167, 121, 204},
                               {233, 180, 86}, {0, 0, 0},    {0, 159, 230}, {128, 128, 128}};
const cv::LineTypes kAA = cv::LINE_AA;
const int kFont = cv::FONT_HERSHEY_SIMPLEX;

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int align_x = 0,
          int align_y = 0, const cv::Scalar& colour = kBlack) {
  int base = 0;
  const cv::Size size = cv::getTextSize(s, kFont, scale, 1, &base);
  at.x -= align_x == 1 ? size.width / 2 : align_x == 2 ? size.width : 0;
  at.y += align_y == 1 ? size.height / 2 : align_y == 2 ? size.height : 0;
  cv::putText(img, s, at, kFont, scale, colour, 1, kAA);
}

std::string tick_label(double v) { return fmt::format("{:g}", std::round(v * 1000) / 1000); }

}  // namespace

std::string LinePlot::validate() const {
  if (x.empty()) return "no x values";
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!(x[i] > x[i - 1])) return "x values must increase";
  for (double v : x)
    if (!std::isfinite(v)) return "x values must be finite";
  if (series.empty()) return "no series";
  for (const auto& s : series)
    if (s.y.size() != x.size()) return "series '" + s.name + "' has not one value per x";
  if (!(y_max > y_min)) return "y_max must exceed y_min";
  if (width < 300 || height < 200 || width > 4000 || height > 4000)
    return "size must be within 300x200 .. 4000x4000";
  return {};
}

std::vector<unsigned char> plot_png(const LinePlot& p) {
  if (auto e = p.validate(); !e.empty()) throw std::invalid_argument("plot: " + e);
  cv::Mat img(p.height, p.width, CV_8UC3, kWhite);
  const int left = 80, right = 230, top = 50, bottom = 70;
  const cv::Rect area(left, top, p.width - left - right, p.height - top - bottom);
  const double x0 = p.x.front(), x1 = p.x.size() > 1 ? p.x.back() : p.x.front() + 1;
  auto px = [&](double x, double y) {
    const double u = (x - x0) / (x1 - x0), v = (y - p.y_min) / (p.y_max - p.y_min);
    return cv::Point(area.x + static_cast<int>(std::lround(u * area.width)),
                     area.y + area.height - static_cast<int>(std::lround(v * area.height)));
  };
  // Grid and ticks: y in tenths of the range, x at the data points.
  for (int k = 0; k <= 10; ++k) {
    const double y = p.y_min + (p.y_max - p.y_min) * k / 10.0;
    const cv::Point a = px(x0, y), b = px(x1, y);
    cv::line(img, a, b, kGrid, 1, kAA);
    cv::line(img, a, a - cv::Point(6, 0), kBlack, 1, kAA);
    if (k % 2 == 0) text(img, tick_label(y), a - cv::Point(10, 0), 0.45, 2, 1);
  }
  for (double x : p.x) {
    const cv::Point a = px(x, p.y_min), b = px(x, p.y_max);
    cv::line(img, a, b, kGrid, 1, kAA);
    cv::line(img, a, a + cv::Point(0, 6), kBlack, 1, kAA);
    text(img, tick_label(x), a + cv::Point(0, 12), 0.45, 1, 2);
  }
  cv::rectangle(img, area, kBlack, 1, kAA);
  text(img, p.title, cv::Point(p.width / 2, 18), 0.6, 1, 1);
  text(img, p.x_label, cv::Point(area.x + area.width / 2, p.height - 18), 0.5, 1, 0);
  // The y label, rotated: drawn on its own image, then turned by 90 degrees.
  {
    int base = 0;
    const cv::Size s = cv::getTextSize(p.y_label, kFont, 0.5, 1, &base);
    cv::Mat label(s.height + base + 4, s.width + 4, CV_8UC3, kWhite);
    cv::putText(label, p.y_label, cv::Point(2, s.height + 2), kFont, 0.5, kBlack, 1, kAA);
    cv::rotate(label, label, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y = std::max(0, area.y + area.height / 2 - label.rows / 2);
    if (label.cols < left - 50 && y + label.rows <= img.rows)
      label.copyTo(img(cv::Rect(8, y, label.cols, label.rows)));
  }
  // Series: lines between finite neighbours, markers, legend on the right.
  for (std::size_t s = 0; s < p.series.size(); ++s) {
    const cv::Scalar colour = kColours[s % std::size(kColours)];
    const auto& y = p.series[s].y;
    // A small vertical offset per series keeps equal lines (e.g. all at 1.0) distinguishable.
    const cv::Point shift(0, static_cast<int>(s % 4) - 1);
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (!std::isfinite(y[i])) continue;
      const cv::Point a = px(p.x[i], std::clamp(y[i], p.y_min, p.y_max)) + shift;
      if (i + 1 < y.size() && std::isfinite(y[i + 1]))
        cv::line(img, a, px(p.x[i + 1], std::clamp(y[i + 1], p.y_min, p.y_max)) + shift, colour, 2,
                 kAA);
      cv::circle(img, a, 4, colour, cv::FILLED, kAA);
    }
    const cv::Point l(area.x + area.width + 20, area.y + 20 + 26 * static_cast<int>(s));
    cv::line(img, l, l + cv::Point(28, 0), colour, 2, kAA);
    cv::circle(img, l + cv::Point(14, 0), 4, colour, cv::FILLED, kAA);
    text(img, p.series[s].name, l + cv::Point(36, 0), 0.45, 0, 1);
  }
  std::vector<unsigned char> png = encode_png(img);
  if (png.empty()) throw std::invalid_argument("plot: PNG encoding failed");
  return png;
}

}  // namespace ksmc::scene
