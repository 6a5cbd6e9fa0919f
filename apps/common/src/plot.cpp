#include "plv/plot/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plv::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickFont = 0.42;
constexpr double kLabelFont = 0.5;
constexpr double kTitleFont = 0.6;

cv::Scalar bgr(Color c) { return cv::Scalar(c.b, c.g, c.r); }

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

void text(cv::Mat& img, const std::string& s, cv::Point org, double scale, int thick = 1,
          const cv::Scalar& col = cv::Scalar(0, 0, 0)) {
  cv::putText(img, s, org, kFont, scale, col, thick, cv::LINE_AA);
}

cv::Size text_size(const std::string& s, double scale, int thick = 1) {
  int base = 0;
  return cv::getTextSize(s, kFont, scale, thick, &base);
}

/// Text centred horizontally on x with its baseline at y.
void text_centered(cv::Mat& img, const std::string& s, int x, int y, double scale, int thick = 1) {
  const cv::Size sz = text_size(s, scale, thick);
  text(img, s, cv::Point(x - sz.width / 2, y), scale, thick);
}

/// Text rotated 90 deg counter-clockwise, centred vertically on y, left edge at x.
void text_vertical(cv::Mat& img, const std::string& s, int x, int y, double scale) {
  if (s.empty()) return;
  const cv::Size sz = text_size(s, scale);
  cv::Mat tmp(sz.height + 8, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  text(tmp, s, cv::Point(2, sz.height + 2), scale);
  cv::Mat rot;
  cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int top = std::clamp(y - rot.rows / 2, 0, std::max(0, img.rows - rot.rows));
  const int left = std::clamp(x, 0, std::max(0, img.cols - rot.cols));
  if (rot.cols > img.cols || rot.rows > img.rows) return;
  rot.copyTo(img(cv::Rect(left, top, rot.cols, rot.rows)));
}

std::string format_tick(double v, double step, bool log_axis) {
  char buf[32];
  if (log_axis) {
    const double e = std::round(v);
    if (e >= -3 && e <= 4) {
      std::snprintf(buf, sizeof(buf), "%g", std::pow(10.0, e));
    } else {
      std::snprintf(buf, sizeof(buf), "1e%d", static_cast<int>(e));
    }
    return buf;
  }
  if (std::abs(v) < 1e-12 * std::max(1.0, step)) v = 0.0;
  const double a = std::max(std::abs(v), step);
  if (a >= 1e5 || a < 1e-3) {
    std::snprintf(buf, sizeof(buf), "%.2g", v);
  } else {
    // Fewest decimals that represent the step exactly (2.5 needs one, 0.25 two).
    int decimals = 0;
    while (decimals < 6) {
      const double scaled = step * std::pow(10.0, decimals);
      if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) break;
      ++decimals;
    }
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  }
  return buf;
}

void dashed_line(cv::Mat& img, cv::Point2d a, cv::Point2d b, const cv::Scalar& col, int thick) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (len < 1e-9) return;
  constexpr double kDash = 8.0, kGap = 6.0;
  for (double s = 0.0; s < len; s += kDash + kGap) {
    const double e = std::min(len, s + kDash);
    const cv::Point2d p = a + (b - a) * (s / len);
    const cv::Point2d q = a + (b - a) * (e / len);
    cv::line(img, cv::Point(cvRound(p.x), cvRound(p.y)), cv::Point(cvRound(q.x), cvRound(q.y)), col, thick,
             cv::LINE_AA);
  }
}

void draw_axes(cv::Mat& img, const cv::Rect& cell, const Axes& ax) {
  // Layout inside the cell.
  const int left = 78, right = 18, top = ax.title.empty() ? 14 : 34, bottom = 52;
  cv::Rect plot(cell.x + left, cell.y + top, cell.width - left - right, cell.height - top - bottom);
  if (plot.width < 20 || plot.height < 20) return;

  const auto ty = [&](double y) { return ax.log_y ? (y > 0.0 ? std::log10(y) : std::nan("")) : y; };
  Range xr, yr;
  for (const Series& s : ax.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(ty(s.y[i]))) continue;
      xr.add(s.x[i]);
      yr.add(ty(s.y[i]));
    }
  }
  if (!xr.valid()) xr = Range{0.0, 1.0};
  if (!yr.valid()) yr = Range{0.0, 1.0};
  if (xr.hi - xr.lo < 1e-12) {
    xr.lo -= 0.5;
    xr.hi += 0.5;
  }
  if (yr.hi - yr.lo < 1e-12) {
    yr.lo -= 0.5 * std::max(1.0, std::abs(yr.lo));
    yr.hi += 0.5 * std::max(1.0, std::abs(yr.hi));
  }
  const double xpad = ax.equal_aspect ? 0.05 * (xr.hi - xr.lo) : 0.0;
  const double ypad = 0.05 * (yr.hi - yr.lo);
  double x0 = ax.x_min ? *ax.x_min : xr.lo - xpad;
  double x1 = ax.x_max ? *ax.x_max : xr.hi + xpad;
  double y0 = ax.y_min ? ty(*ax.y_min) : yr.lo - ypad;
  double y1 = ax.y_max ? ty(*ax.y_max) : yr.hi + ypad;
  if (!(x1 > x0)) x1 = x0 + 1.0;
  if (!(y1 > y0)) y1 = y0 + 1.0;
  if (ax.equal_aspect) {
    const double sx = (x1 - x0) / plot.width, sy = (y1 - y0) / plot.height;
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    x0 = cx - 0.5 * s * plot.width;
    x1 = cx + 0.5 * s * plot.width;
    y0 = cy - 0.5 * s * plot.height;
    y1 = cy + 0.5 * s * plot.height;
  }
  const auto px = [&](double x) { return plot.x + (x - x0) / (x1 - x0) * plot.width; };
  const auto py = [&](double y) { return plot.y + plot.height - (y - y0) / (y1 - y0) * plot.height; };

  // Grid and ticks.
  const cv::Scalar grid(225, 225, 225), black(0, 0, 0);
  std::vector<double> xt = nice_ticks(x0, x1, std::max(3, plot.width / 110));
  std::vector<double> yt;
  if (ax.log_y) {
    for (double e = std::ceil(y0); e <= y1 + 1e-9; e += 1.0) yt.push_back(e);
    if (yt.size() < 2) yt = nice_ticks(y0, y1, 4);
  } else {
    yt = nice_ticks(y0, y1, std::max(3, plot.height / 60));
  }
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double x : xt) {
    if (x < x0 - 1e-12 || x > x1 + 1e-12) continue;
    const int X = cvRound(px(x));
    cv::line(img, {X, plot.y}, {X, plot.y + plot.height}, grid, 1);
    cv::line(img, {X, plot.y + plot.height}, {X, plot.y + plot.height + 5}, black, 1);
    text_centered(img, format_tick(x, xstep, false), X, plot.y + plot.height + 20, kTickFont);
  }
  for (double y : yt) {
    if (y < y0 - 1e-12 || y > y1 + 1e-12) continue;
    const int Y = cvRound(py(y));
    cv::line(img, {plot.x, Y}, {plot.x + plot.width, Y}, grid, 1);
    cv::line(img, {plot.x - 5, Y}, {plot.x, Y}, black, 1);
    const std::string s = format_tick(y, ystep, ax.log_y);
    const cv::Size sz = text_size(s, kTickFont);
    text(img, s, cv::Point(plot.x - 8 - sz.width, Y + sz.height / 2), kTickFont);
  }

  // Data, clipped to the plot rectangle (drawing into a sub-image clips).
  cv::Mat roi = img(plot);
  const cv::Point2d off(plot.x, plot.y);
  for (const Series& s : ax.series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    const cv::Scalar col = bgr(s.color);
    bool have_prev = false;
    cv::Point2d prev;
    for (std::size_t i = 0; i < n; ++i) {
      const double yv = ty(s.y[i]);
      if (!std::isfinite(s.x[i]) || !std::isfinite(yv)) {
        have_prev = false;
        continue;
      }
      const cv::Point2d p = cv::Point2d(px(s.x[i]), py(yv)) - off;
      if (s.style == Style::kMarkers) {
        cv::circle(roi, cv::Point(cvRound(p.x), cvRound(p.y)), s.marker_px, col, cv::FILLED, cv::LINE_AA);
      } else if (have_prev) {
        if (s.style == Style::kDashed) {
          dashed_line(roi, prev, p, col, s.thickness);
        } else {
          cv::line(roi, cv::Point(cvRound(prev.x), cvRound(prev.y)), cv::Point(cvRound(p.x), cvRound(p.y)), col,
                   s.thickness, cv::LINE_AA);
        }
      }
      prev = p;
      have_prev = true;
    }
  }
  cv::rectangle(img, plot, black, 1);

  // Labels and title.
  if (!ax.xlabel.empty()) text_centered(img, ax.xlabel, plot.x + plot.width / 2, plot.y + plot.height + 42, kLabelFont);
  text_vertical(img, ax.ylabel, cell.x + 4, plot.y + plot.height / 2, kLabelFont);
  if (!ax.title.empty()) text_centered(img, ax.title, plot.x + plot.width / 2, cell.y + 24, kTitleFont, 1);

  // Legend (top right, inside the plot).
  if (!ax.legend) return;
  std::vector<const Series*> listed;
  int wmax = 0;
  for (const Series& s : ax.series) {
    if (s.label.empty()) continue;
    listed.push_back(&s);
    wmax = std::max(wmax, text_size(s.label, kTickFont).width);
  }
  if (listed.empty()) return;
  const int row_h = 18, sample_w = 28;
  const int lw = wmax + sample_w + 22, lh = static_cast<int>(listed.size()) * row_h + 10;
  const cv::Rect box(plot.x + plot.width - lw - 8, plot.y + 8, lw, lh);
  cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, box, cv::Scalar(160, 160, 160), 1);
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const Series& s = *listed[i];
    const int yc = box.y + 5 + static_cast<int>(i) * row_h + row_h / 2;
    const cv::Point a(box.x + 8, yc), b(box.x + 8 + sample_w, yc);
    if (s.style == Style::kMarkers) {
      cv::circle(img, (a + b) / 2, std::max(3, s.marker_px), bgr(s.color), cv::FILLED, cv::LINE_AA);
    } else if (s.style == Style::kDashed) {
      dashed_line(img, a, b, bgr(s.color), s.thickness);
    } else {
      cv::line(img, a, b, bgr(s.color), s.thickness, cv::LINE_AA);
    }
    text(img, s.label, cv::Point(b.x + 8, yc + 5), kTickFont);
  }
}

}  // namespace

Color cycle_color(int i) {
  static constexpr Color kCycle[] = {kBlue, kOrange, kGreen, kRed, kPurple, {140, 86, 75}, {227, 119, 194}, kGray};
  constexpr int n = static_cast<int>(sizeof(kCycle) / sizeof(kCycle[0]));
  return kCycle[((i % n) + n) % n];
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || target < 1) return out;
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (int i = 0; i < 1000; ++i) {
    const double v = first + i * step;
    if (v > hi + 1e-9 * step) break;
    out.push_back(v);
  }
  return out;
}

bool save_png(const Figure& fig, const std::string& path, std::string* error) {
  cv::Mat img(fig.height, fig.width, CV_8UC3, cv::Scalar(255, 255, 255));
  const int title_h = fig.title.empty() ? 0 : 34;
  const int rows = std::max(1, fig.rows), cols = std::max(1, fig.cols);
  const int cw = fig.width / cols, ch = (fig.height - title_h) / rows;
  if (!fig.title.empty()) text_centered(img, fig.title, fig.width / 2, 24, 0.7, 2);
  for (std::size_t i = 0; i < fig.panels.size() && static_cast<int>(i) < rows * cols; ++i) {
    const int r = static_cast<int>(i) / cols, c = static_cast<int>(i) % cols;
    draw_axes(img, cv::Rect(c * cw, title_h + r * ch, cw, ch), fig.panels[i]);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, img);
  } catch (const cv::Exception& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
  if (!ok && error != nullptr) *error = "cv::imwrite failed for " + path;
  return ok;
}

}  // namespace plv::plot
