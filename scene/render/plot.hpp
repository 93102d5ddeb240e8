#pragma once
/// Line plots as PNG bytes (OpenCV drawing): axes with ticks and labels, one coloured line with
/// markers per series and a legend. Used for the noise sweep of `scene eval`.

#include <string>
#include <vector>

namespace ksmc::scene {

struct PlotSeries {
  std::string name;
  std::vector<double> y;  ///< one value per x; NaN leaves a gap
};

struct LinePlot {
  std::string title;
  std::string x_label, y_label;
  std::vector<double> x;  ///< increasing
  std::vector<PlotSeries> series;
  double y_min = 0.0, y_max = 1.0;  ///< the y range (default 0..1, for fractions)
  int width = 900, height = 560;    ///< pixels
  /// Empty when the plot can be drawn, else why not.
  [[nodiscard]] std::string validate() const;
};

/// The plot encoded as PNG. Throws std::invalid_argument when validate() fails.
[[nodiscard]] std::vector<unsigned char> plot_png(const LinePlot& plot);

}  // namespace ksmc::scene
