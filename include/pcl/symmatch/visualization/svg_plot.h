#pragma once

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A line plot written as a standalone SVG file: curves with a legend, axes with
 * ticks, for the accuracy curves of the evaluation and the loss curves of training.
 * \ingroup symmatch
 */
class SvgPlot
{
public:
  /** \brief The plot's title and axis labels. */
  SvgPlot (std::string title, std::string x_label, std::string y_label);

  /** \brief Adds a curve through the points (x[i], y[i]); non-finite points are skipped. */
  void
  addCurve (const std::string& name, const std::vector<double>& x, const std::vector<double>& y);

  /** \brief Fixes the y range (otherwise it spans the data). */
  void
  setYRange (double low, double high);

  /** \brief The SVG document. */
  std::string
  toString () const;

  /** \brief Writes toString () atomically; false with a one-line error on failure. */
  bool
  save (const std::string& path, std::string& error) const;

private:
  struct Curve
  {
    std::string name;
    std::vector<double> x, y;
  };

  std::string title_, x_label_, y_label_;
  std::vector<Curve> curves_;
  bool fixed_y_ = false;
  double y_low_ = 0.0, y_high_ = 1.0;
};

}  // namespace symmatch
}  // namespace pcl
