#include "common/atomic_file.h"
#include <pcl/symmatch/visualization/svg_plot.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace pcl {
namespace symmatch {

namespace {

constexpr double kWidth = 720, kHeight = 480;
constexpr double kLeft = 70, kRight = 200, kTop = 40, kBottom = 60;  // margins; the legend is on the right
// Distinguishable on white and for the common colour-vision deficiencies (Okabe and Ito).
const char* const kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"};

/** \brief Text safe inside SVG elements and attributes. */
std::string
escape (const std::string& text)
{
  std::string out;
  for (char c : text)
    switch (c) {
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '&':
      out += "&amp;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  return out;
}

/** \brief A tick spacing of 1, 2 or 5 times a power of ten giving about five ticks. */
double
tickStep (double span)
{
  const double raw = span / 5.0;
  const double power = std::pow (10.0, std::floor (std::log10 (raw)));
  for (double factor : {1.0, 2.0, 5.0})
    if (factor * power >= raw)
      return factor * power;
  return 10.0 * power;
}

std::string
number (double value)
{
  char text[32];
  std::snprintf (text, sizeof text, "%g", std::abs (value) < 1e-12 ? 0.0 : value);
  return text;
}

}  // namespace

SvgPlot::SvgPlot (std::string title, std::string x_label, std::string y_label)
: title_ (std::move (title)), x_label_ (std::move (x_label)), y_label_ (std::move (y_label))
{}

void
SvgPlot::addCurve (const std::string& name, const std::vector<double>& x, const std::vector<double>& y)
{
  Curve curve{name, {}, {}};
  for (std::size_t i = 0; i < std::min (x.size (), y.size ()); ++i)
    if (std::isfinite (x[i]) && std::isfinite (y[i])) {
      curve.x.push_back (x[i]);
      curve.y.push_back (y[i]);
    }
  curves_.push_back (std::move (curve));
}

void
SvgPlot::setYRange (double low, double high)
{
  fixed_y_ = true;
  y_low_ = low;
  y_high_ = high;
}

std::string
SvgPlot::toString () const
{
  double x_low = std::numeric_limits<double>::infinity (), x_high = -x_low;
  double y_low = x_low, y_high = -x_low;
  for (const Curve& curve : curves_)
    for (std::size_t i = 0; i < curve.x.size (); ++i) {
      x_low = std::min (x_low, curve.x[i]);
      x_high = std::max (x_high, curve.x[i]);
      y_low = std::min (y_low, curve.y[i]);
      y_high = std::max (y_high, curve.y[i]);
    }
  if (fixed_y_) {
    y_low = y_low_;
    y_high = y_high_;
  }
  // No data, or a single value: a unit span keeps the scales finite.
  if (!(x_high > x_low)) {
    x_low = std::isfinite (x_low) ? x_low - 0.5 : 0.0;
    x_high = x_low + 1.0;
  }
  if (!(y_high > y_low)) {
    y_low = std::isfinite (y_low) ? y_low - 0.5 : 0.0;
    y_high = y_low + 1.0;
  }
  const double plot_width = kWidth - kLeft - kRight, plot_height = kHeight - kTop - kBottom;
  const auto px = [&] (double x) { return kLeft + (x - x_low) / (x_high - x_low) * plot_width; };
  const auto py = [&] (double y) { return kTop + (y_high - y) / (y_high - y_low) * plot_height; };

  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    number (kWidth) + "\" height=\"" + number (kHeight) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" "
                    "fill=\"white\"/>\n";
  svg += "<text x=\"" + number (kLeft + plot_width / 2) + "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">" +
         escape (title_) + "</text>\n";
  const double x_step = tickStep (x_high - x_low), y_step = tickStep (y_high - y_low);
  for (double x = std::ceil (x_low / x_step - 1e-9) * x_step; x <= x_high + 1e-9 * x_step; x += x_step)
    svg += "<line x1=\"" + number (px (x)) + "\" y1=\"" + number (kTop) + "\" x2=\"" + number (px (x)) + "\" y2=\"" +
           number (kTop + plot_height) + "\" stroke=\"#ddd\"/>\n<text x=\"" + number (px (x)) + "\" y=\"" +
           number (kTop + plot_height + 18) + "\" text-anchor=\"middle\">" + number (x) + "</text>\n";
  for (double y = std::ceil (y_low / y_step - 1e-9) * y_step; y <= y_high + 1e-9 * y_step; y += y_step)
    svg += "<line x1=\"" + number (kLeft) + "\" y1=\"" + number (py (y)) + "\" x2=\"" + number (kLeft + plot_width) +
           "\" y2=\"" + number (py (y)) + "\" stroke=\"#ddd\"/>\n<text x=\"" + number (kLeft - 6) + "\" y=\"" +
           number (py (y) + 4) + "\" text-anchor=\"end\">" + number (y) + "</text>\n";
  svg += "<rect x=\"" + number (kLeft) + "\" y=\"" + number (kTop) + "\" width=\"" + number (plot_width) +
         "\" height=\"" + number (plot_height) + "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + number (kLeft + plot_width / 2) + "\" y=\"" + number (kHeight - 15) +
         "\" text-anchor=\"middle\">" + escape (x_label_) + "</text>\n";
  svg += "<text transform=\"translate(18," + number (kTop + plot_height / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape (y_label_) + "</text>\n";
  for (std::size_t c = 0; c < curves_.size (); ++c) {
    const std::string colour = kColours[c % (sizeof kColours / sizeof kColours[0])];
    std::string points;
    for (std::size_t i = 0; i < curves_[c].x.size (); ++i)
      points += (i ? " " : "") + number (px (curves_[c].x[i])) + "," +
                number (py (std::clamp (curves_[c].y[i], y_low, y_high)));
    svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"2\" points=\"" + points + "\"/>\n";
    const double legend_y = kTop + 10 + 20 * double (c);
    svg += "<line x1=\"" + number (kWidth - kRight + 15) + "\" y1=\"" + number (legend_y) + "\" x2=\"" +
           number (kWidth - kRight + 40) + "\" y2=\"" + number (legend_y) + "\" stroke=\"" + colour +
           "\" stroke-width=\"2\"/>\n<text x=\"" + number (kWidth - kRight + 46) + "\" y=\"" + number (legend_y + 4) +
           "\">" + escape (curves_[c].name) + "</text>\n";
  }
  return svg + "</svg>\n";
}

bool
SvgPlot::save (const std::string& path, std::string& error) const
{
  return replaceFileContents (path, toString (), error);
}

}  // namespace symmatch
}  // namespace pcl
