#pragma once
// Line plots as PNG (training curves, bar charts) with OpenCV only: no plotting dependency.
#include <string>
#include <vector>

namespace gaml_cli {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

/// Writes a line plot of `series` to `path` (PNG, atomically). Empty series are skipped.
void writeLinePlot(const std::string& path, const std::string& title, const std::string& x_label,
                   const std::vector<Series>& series);

/// Writes a bar chart (values in percent, 0..100) with one labelled bar per entry.
void writeBarChart(const std::string& path, const std::string& title, const std::vector<std::string>& labels,
                   const std::vector<double>& values);

}  // namespace gaml_cli
