#pragma once
// A tiny line/scatter plotter for the programs' PNG figures (OpenCV drawing underneath; this header
// does not include OpenCV). One Figure is a grid of Axes panels; each Axes draws any number of Series
// with ticks, labels, a title and a legend.
//
//   plv::plot::Figure fig;  fig.rows = 2;
//   auto& ax = fig.panels.emplace_back();  ax.title = "NEES";  ax.xlabel = "t [s]";
//   ax.series.push_back({"iekf", t, nees, plv::plot::kBlue});
//   plv::plot::save_png(fig, "out/nees.png");
#include <optional>
#include <string>
#include <vector>

namespace plv::plot {

struct Color {
  unsigned char r = 0, g = 0, b = 0;
};
inline constexpr Color kBlue{31, 119, 180};
inline constexpr Color kOrange{255, 127, 14};
inline constexpr Color kGreen{44, 160, 44};
inline constexpr Color kRed{214, 39, 40};
inline constexpr Color kPurple{148, 103, 189};
inline constexpr Color kGray{127, 127, 127};
inline constexpr Color kBlack{0, 0, 0};
/// The i-th colour of a fixed cycle (blue, orange, green, red, purple, ...).
Color cycle_color(int i);

enum class Style { kLine, kDashed, kMarkers };

struct Series {
  std::string label;  ///< empty: not listed in the legend
  std::vector<double> x, y;
  Color color = kBlue;
  Style style = Style::kLine;
  int thickness = 2;  ///< line width [px]
  int marker_px = 3;  ///< marker radius [px]
};

struct Axes {
  std::string title, xlabel, ylabel;
  std::vector<Series> series;
  std::optional<double> x_min, x_max, y_min, y_max;  ///< fixed limits (otherwise from the data)
  bool equal_aspect = false;                         ///< one data unit is as long on both axes
  bool log_y = false;                                ///< logarithmic y axis (non-positive values are skipped)
  bool legend = true;
};

struct Figure {
  int width = 1200, height = 800;  ///< [px] the whole figure
  int rows = 1, cols = 1;          ///< panel grid, filled row by row
  std::string title;               ///< optional title above the grid
  std::vector<Axes> panels;
};

/// "Nice" tick positions covering [lo, hi] (about `target` of them, steps 1, 2, 5 x 10^k).
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

/// Render and write a PNG. Returns false (with a reason) if the file cannot be written.
bool save_png(const Figure& fig, const std::string& path, std::string* error = nullptr);

}  // namespace plv::plot
