#include "vehsim/render/chart.hpp"

#include "font5x7.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace vehsim {

namespace {

using Rgb = std::array<std::uint8_t, 3>;

constexpr Rgb kWhite{255, 255, 255}, kInk{40, 40, 40}, kGrid{225, 225, 225};
constexpr Rgb kPalette[] = {{31, 119, 180}, {214, 39, 40},  {44, 160, 44}, {148, 103, 189},
                            {255, 127, 14}, {23, 190, 207}, {140, 86, 75}, {127, 127, 127}};
constexpr int kText = 2;       // pixels per font pixel
constexpr int kRowPx = 24;     // height of one row
constexpr int kTitlePx = 44;   // title band
constexpr int kLegendPx = 28;  // legend band
constexpr int kAxisPx = 56;    // ticks and axis name under the plot
constexpr int kPadPx = 16;
constexpr std::size_t kMaxLabelChars = 36;  // longer labels keep their end
constexpr int kTicks = 6;                   // about this many ticks on the value axis
constexpr int kMinBoxPx = 7;                // narrowest box drawn
constexpr int kMaxTicks = 4 * kTicks;       // whatever the rounding of the range

int text_width(const std::string& s) { return font::text_width(s, kText); }

/// An RGB canvas with rectangles and text.
class Canvas {
 public:
  Canvas(int w, int h) {
    img_.width = w;
    img_.height = h;
    img_.rgb.assign(static_cast<std::size_t>(w) * h * 3, 255);
  }
  void rect(int x0, int y0, int x1, int y1, const Rgb& c) {
    x0 = std::clamp(x0, 0, img_.width), x1 = std::clamp(x1, 0, img_.width);
    y0 = std::clamp(y0, 0, img_.height), y1 = std::clamp(y1, 0, img_.height);
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        std::copy(c.begin(), c.end(), &img_.rgb[(static_cast<std::size_t>(y) * img_.width + x) * 3]);
  }
  void frame(int x0, int y0, int x1, int y1, const Rgb& c) {
    rect(x0, y0, x1, y0 + 1, c);
    rect(x0, y1 - 1, x1, y1, c);
    rect(x0, y0, x0 + 1, y1, c);
    rect(x1 - 1, y0, x1, y1, c);
  }
  /// Text with its top-left corner at (x, y).
  void text(int x, int y, const std::string& s, const Rgb& c) {
    font::for_each_pixel(s, x, y, kText, [&](int x0, int y0) { rect(x0, y0, x0 + kText, y0 + kText, c); });
  }
  Image take() { return std::move(img_); }

 private:
  Image img_;
};

std::string short_label(const std::string& s) {
  return s.size() <= kMaxLabelChars ? s : ".." + s.substr(s.size() - (kMaxLabelChars - 2));
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2f", v);
  return buf;
}

double nice_step(double range) {
  const double raw = range / kTicks, mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

/// The chart's frame: labels, title, legend, value axis; maps values to columns.
class Layout {
 public:
  Layout(const Chart& c, double lo, double hi) : chart_(c) {
    if (c.rows.empty()) throw std::invalid_argument("chart: no rows");
    if (c.rows.size() > kMaxChartRows) throw std::invalid_argument("chart: more than kMaxChartRows rows");
    int label_w = 0;
    for (const ChartRow& r : c.rows) label_w = std::max(label_w, text_width(short_label(r.label)));
    x0_ = kPadPx + label_w + kPadPx;
    x1_ = std::max(x0_ + 200, c.width_px - kPadPx - text_width("00000"));
    place_legend();
    y0_ = kTitlePx + legend_rows_ * kLegendPx;
    y1_ = y0_ + static_cast<int>(c.rows.size()) * kRowPx;
    height_ = y1_ + kAxisPx;
    step_ = nice_step(hi > lo ? hi - lo : 1.0);
    lo_ = std::floor(lo / step_) * step_;
    hi_ = std::max(lo_ + step_, std::ceil(hi / step_) * step_);
  }
  int width() const { return std::max(chart_.width_px, x1_ + kPadPx + text_width("00000")); }
  int height() const { return height_; }
  int column(double v) const { return x0_ + static_cast<int>(std::lround((v - lo_) / (hi_ - lo_) * (x1_ - x0_))); }
  int row_top(std::size_t k) const { return y0_ + static_cast<int>(k) * kRowPx; }
  int right() const { return x1_; }

  void draw(Canvas& cv) const {
    cv.text(kPadPx, kPadPx, chart_.title, kInk);
    for (std::size_t s = 0; s < chart_.series.size(); ++s) {
      const auto [lx, ly] = legend_at_[s];
      cv.rect(lx, ly + 4, lx + 14, ly + 18, kPalette[s % std::size(kPalette)]);
      cv.text(lx + 20, ly + 4, chart_.series[s], kInk);
    }
    const int ticks = std::min(kMaxTicks, static_cast<int>(std::llround((hi_ - lo_) / step_)));
    for (int i = 0; i <= ticks; ++i) {
      const double v = lo_ + i * step_;
      const int x = column(v);
      cv.rect(x, y0_, x + 1, y1_, kGrid);
      const std::string t = number_text(v);
      cv.text(x - text_width(t) / 2, y1_ + 8, t, kInk);
    }
    cv.frame(x0_, y0_, x1_ + 1, y1_, kInk);
    cv.text((x0_ + x1_ - text_width(chart_.axis)) / 2, y1_ + 32, chart_.axis, kInk);
    // A label once for its run of rows, a line between runs.
    for (std::size_t k = 0; k < chart_.rows.size(); ++k) {
      if (k > 0 && chart_.rows[k].label == chart_.rows[k - 1].label) continue;
      const std::string l = short_label(chart_.rows[k].label);
      cv.text(x0_ - kPadPx - text_width(l), row_top(k) + (kRowPx - font::kHeight * kText) / 2, l, kInk);
      if (k > 0) cv.rect(x0_, row_top(k), x1_, row_top(k) + 1, kGrid);
    }
  }

 private:
  /// Legend entries left to right, on as many lines as the width needs.
  void place_legend() {
    int lx = kPadPx, row = 0;
    const int right = x1_ + kPadPx + text_width("00000");
    for (const std::string& name : chart_.series) {
      const int w = 20 + text_width(name) + 2 * kPadPx;
      if (lx > kPadPx && lx + w > right) lx = kPadPx, ++row;
      legend_at_.emplace_back(lx, kTitlePx + row * kLegendPx);
      lx += w;
    }
    legend_rows_ = std::max(1, row + 1);
  }

  const Chart& chart_;
  std::vector<std::pair<int, int>> legend_at_;
  int legend_rows_ = 1;
  int x0_, x1_, y0_, y1_, height_;
  double lo_, hi_, step_;
};

/// The range of all values, from 0 when the chart asks.
std::pair<double, double> value_range(const Chart& c) {
  double lo = INFINITY, hi = -INFINITY;
  for (const ChartRow& r : c.rows)
    for (double v : r.values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (c.from_zero) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  return {lo, hi};
}

void draw_none(Canvas& cv, const Layout& l, std::size_t k) {
  cv.text(l.column(0) + 6, l.row_top(k) + (kRowPx - font::kHeight * kText) / 2, "NONE", kInk);
}

}  // namespace

Quartiles quartiles(std::vector<double> v) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  if (v.empty()) return {NAN, NAN, NAN};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(std::floor(pos));
    const double f = pos - static_cast<double>(i);
    return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
  };
  return {at(0.25), at(0.5), at(0.75)};
}

namespace {

/// The frame of `chart`, then each row drawn by `draw_row(canvas, layout, k)`, which returns false
/// for a row with nothing to draw (labelled NONE).
template <class DrawRow>
Image draw_chart(const Chart& chart, DrawRow&& draw_row) {
  const auto [lo, hi] = value_range(chart);
  const Layout l(chart, lo, hi);
  Canvas cv(l.width(), l.height());
  l.draw(cv);
  for (std::size_t k = 0; k < chart.rows.size(); ++k)
    if (!draw_row(cv, l, k)) draw_none(cv, l, k);
  return cv.take();
}

/// One box and its whiskers and outliers in row k.
void draw_box(Canvas& cv, const Layout& l, std::size_t k, const ChartRow& r, const Quartiles& q) {
  const Rgb& c = kPalette[r.series % std::size(kPalette)];
  const double iqr = q.q3 - q.q1;
  double wlo = q.q1, whi = q.q3;
  for (double v : r.values)
    if (std::isfinite(v) && v >= q.q1 - 1.5 * iqr && v <= q.q3 + 1.5 * iqr)
      wlo = std::min(wlo, v), whi = std::max(whi, v);
  const int top = l.row_top(k) + 4, bottom = l.row_top(k) + kRowPx - 4, mid = (top + bottom) / 2;
  cv.rect(l.column(wlo), mid, l.column(whi) + 1, mid + 1, kInk);
  cv.rect(l.column(wlo), top + 3, l.column(wlo) + 1, bottom - 3, kInk);
  cv.rect(l.column(whi), top + 3, l.column(whi) + 1, bottom - 3, kInk);
  // The box at least kMinBoxPx wide, so a row of equal values shows.
  const int b0 = std::min(l.column(q.q1), l.column(q.median) - kMinBoxPx / 2);
  const int b1 = std::max(l.column(q.q3) + 1, l.column(q.median) + kMinBoxPx / 2 + 1);
  cv.rect(b0, top, b1, bottom, c);
  cv.frame(b0, top, b1, bottom, kInk);
  cv.rect(l.column(q.median) - 1, top, l.column(q.median) + 2, bottom, kInk);
  for (double v : r.values)
    if (std::isfinite(v) && (v < wlo || v > whi)) cv.frame(l.column(v) - 2, mid - 2, l.column(v) + 3, mid + 3, c);
}

}  // namespace

Image render_box_chart(const Chart& chart) {
  return draw_chart(chart, [&](Canvas& cv, const Layout& l, std::size_t k) {
    const Quartiles q = quartiles(chart.rows[k].values);
    if (std::isnan(q.median)) return false;
    draw_box(cv, l, k, chart.rows[k], q);
    return true;
  });
}

Image render_bar_chart(const Chart& chart) {
  const double start = std::max(value_range(chart).first, 0.0);
  return draw_chart(chart, [&](Canvas& cv, const Layout& l, std::size_t k) {
    const ChartRow& r = chart.rows[k];
    if (r.values.empty() || !std::isfinite(r.values[0])) return false;
    const int top = l.row_top(k) + 4, bottom = l.row_top(k) + kRowPx - 4;
    const int a = l.column(start), b = l.column(r.values[0]);
    cv.rect(std::min(a, b), top, std::max(a, b) + 1, bottom, kPalette[r.series % std::size(kPalette)]);
    cv.text(std::max(a, b) + 6, top + 1, number_text(r.values[0]), kInk);
    return true;
  });
}

}  // namespace vehsim
