#include "plot.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "pcl_gaml/io/image.h"

namespace gaml_cli {

void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::vector<Series>& series) {
  const int W = 920, H = 500, left = 80, right = 190, top = 40, bottom = 50;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  if (x0 > x1) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  y0 = std::min(y0, 0.0);
  if (y1 - y0 < 1e-12) y1 = y0 + 1;
  auto px = [&](double x, double y) {
    return cv::Point(left + static_cast<int>((x - x0) / (x1 - x0) * (W - left - right)),
                     H - bottom - static_cast<int>((y - y0) / (y1 - y0) * (H - top - bottom)));
  };
  const cv::Scalar axis(60, 60, 60), grid(225, 225, 225);
  for (int g = 0; g <= 5; ++g) {
    const double y = y0 + (y1 - y0) * g / 5.0;
    cv::line(img, px(x0, y), px(x1, y), grid, 1);
    char label[32];
    std::snprintf(label, sizeof(label), "%.3g", y);
    cv::putText(img, label, px(x0, y) + cv::Point(-70, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
    const double x = x0 + (x1 - x0) * g / 5.0;
    std::snprintf(label, sizeof(label), "%.0f", x);
    cv::putText(img, label, px(x, y0) + cv::Point(-10, 18), cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px(x0, y1), px(x1, y0), axis, 1);
  cv::putText(img, title, cv::Point(left, 25), cv::FONT_HERSHEY_SIMPLEX, 0.6, axis, 1, cv::LINE_AA);
  cv::putText(img, x_label, cv::Point(W / 2 - 40, H - 12), cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  const cv::Scalar colours[] = {{200, 90, 30}, {40, 40, 210}, {40, 160, 40}, {160, 40, 160}, {0, 140, 220}};
  int legend = 0;
  for (const auto& s : series) {
    if (s.x.empty()) continue;
    const cv::Scalar c = colours[legend % 5];
    for (size_t i = 1; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i - 1]) && std::isfinite(s.y[i]))
        cv::line(img, px(s.x[i - 1], s.y[i - 1]), px(s.x[i], s.y[i]), c, 2, cv::LINE_AA);
    const cv::Point at(W - right + 15, top + 20 + 22 * legend++);
    cv::line(img, at, at + cv::Point(20, 0), c, 3);
    cv::putText(img, s.name, at + cv::Point(26, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, axis, 1, cv::LINE_AA);
  }
  pcl_gaml::io::writeImage(path, img);
}

void writeBarChart(const std::string& path, const std::string& title, const std::vector<std::string>& labels,
                   const std::vector<double>& values) {
  const int bar = 34, gap = 14, left = 50, top = 40, bottom = 110, plot_h = 300;
  const int W = std::max(400, left + static_cast<int>(labels.size()) * (bar + gap) + 20), H = top + plot_h + bottom;
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar axis(60, 60, 60), grid(225, 225, 225), fill(200, 120, 40);
  for (int g = 0; g <= 4; ++g) {
    const int y = top + plot_h - plot_h * g / 4;
    cv::line(img, {left, y}, {W - 10, y}, grid, 1);
    cv::putText(img, std::to_string(25 * g), {8, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    const int x = left + static_cast<int>(i) * (bar + gap) + gap / 2;
    const double v = std::clamp(values[i], 0.0, 100.0);
    const int h = static_cast<int>(plot_h * v / 100.0);
    cv::rectangle(img, {x, top + plot_h - h}, {x + bar, top + plot_h}, fill, cv::FILLED);
    char text[16];
    std::snprintf(text, sizeof(text), "%.0f", values[i]);
    cv::putText(img, text, {x + 4, top + plot_h - h - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
    // Rotated label: draw on a strip, then rotate it into place.
    cv::Mat strip(bar, bottom - 8, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, labels[i], {2, bar / 2 + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    rotated.copyTo(img(cv::Rect(x, top + plot_h + 6, rotated.cols, rotated.rows)));
  }
  cv::putText(img, title, {left, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.55, axis, 1, cv::LINE_AA);
  pcl_gaml::io::writeImage(path, img);
}

}  // namespace gaml_cli
