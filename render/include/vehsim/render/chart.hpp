// Charts of many races, drawn on the CPU (no OpenGL): horizontal box plots of a distribution per
// row, and bars of one value per row, for lap-time reports.
#pragma once

#include "vehsim/render/snapshot.hpp"

#include <string>
#include <vector>

namespace vehsim {

/// One row of a chart: its label (left of the plot), its series (colour, named in the legend)
/// and its values (box plot: the distribution; bars: the first value).
struct ChartRow {
  std::string label;
  int series = 0;
  std::vector<double> values;
};

struct Chart {
  std::string title;
  std::string axis;                 ///< the value axis ("LAP TIME S")
  std::vector<std::string> series;  ///< legend, one name per series
  std::vector<ChartRow> rows;       ///< top to bottom
  bool from_zero = true;            ///< the value axis starts at 0 (else at the smallest value)
  int width_px = 1200;
};

/// Most rows a chart draws (24 pixels each: the image stays within 4 500 pixels).
constexpr std::size_t kMaxChartRows = 180;

/// Box plots: per row the quartiles as a box, the median as a bar, whiskers to the most extreme
/// values within 1.5 interquartile ranges, points beyond them. Rows without values are labelled
/// "NONE". @throws std::invalid_argument for more than kMaxChartRows rows or no rows.
Image render_box_chart(const Chart& chart);
/// Bars from 0 (or the axis start, when the axis starts above 0) to each row's first value, the
/// value written beside it.
Image render_bar_chart(const Chart& chart);

/// The quartiles the box plots draw (linear interpolation between order statistics, as numpy's
/// default), for tests and tables: {q1, median, q3}. Empty input gives NaN.
struct Quartiles {
  double q1, median, q3;
};
Quartiles quartiles(std::vector<double> values);

}  // namespace vehsim
