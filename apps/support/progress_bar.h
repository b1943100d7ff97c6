#pragma once
// A progress bar on stderr for the long-running programs.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <unistd.h>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief Redraws "[#####     ] 12/380 what, 3.2/s, ETA 1m54s" in place on a terminal;
 * elsewhere (a log file) it prints a line at every tenth of the way and at least once a
 * minute, so logs stay short and a long run still shows it is alive.
 *
 * A job resumed at first of total counts on from first, with the rate measured on this
 * process's share; a job with a time limit shows the earlier of the two ends, marked.
 */
class ProgressBar
{
public:
  ProgressBar (std::size_t total, std::string what, std::size_t first = 0,
               double seconds_left = std::numeric_limits<double>::infinity ())
  : total_ (total), what_ (std::move (what)), first_ (std::min (first, total)), seconds_left_ (seconds_left),
    start_ (std::chrono::steady_clock::now ()), terminal_ (::isatty (STDERR_FILENO) != 0)
  {}

  /** \brief Records that done of total are finished, done counted from 0 also in a resumed
   * job (call from one thread). */
  void
  update (std::size_t done, const std::string& status = "")
  {
    const double elapsed = std::chrono::duration<double> (std::chrono::steady_clock::now () - start_).count ();
    const std::size_t tenth = total_ ? done * 10 / total_ : 10;
    if (!terminal_ && tenth == last_tenth_ && done != total_ && elapsed < last_print_ + 60.0)
      return;
    last_tenth_ = tenth;
    last_print_ = elapsed;
    constexpr int width = 30;
    const int filled = total_ ? int (width * done / total_) : width;
    const double rate = elapsed > 0.0 ? double (done - first_) / elapsed : 0.0;
    const double to_finish = rate > 0.0 ? double (total_ - done) / rate : std::numeric_limits<double>::infinity ();
    const double to_limit = std::max (0.0, seconds_left_ - elapsed);
    const bool limited = done != total_ && to_limit < to_finish;
    std::fprintf (stderr, "%s[%s%s] %zu/%zu %s, %.2f/s, ETA %s%s%s%s", terminal_ ? "\r" : "",
                  std::string (filled, '#').c_str (), std::string (width - filled, ' ').c_str (), done, total_,
                  what_.c_str (), rate,
                  duration (limited                     ? to_limit
                            : std::isfinite (to_finish) ? to_finish
                                                        : 0.0)
                      .c_str (),
                  limited ? " (time limit)" : "", status.empty () ? "" : ", ", status.c_str ());
    std::fprintf (stderr, terminal_ && done != total_ ? "\033[K" : "\n");
    std::fflush (stderr);
  }

  /** \brief "1h02m", "3m07s" or "12s". */
  static std::string
  duration (double seconds)
  {
    const long s = long (seconds + 0.5);
    char text[32];
    if (s >= 3600)
      std::snprintf (text, sizeof text, "%ldh%02ldm", s / 3600, s / 60 % 60);
    else if (s >= 60)
      std::snprintf (text, sizeof text, "%ldm%02lds", s / 60, s % 60);
    else
      std::snprintf (text, sizeof text, "%lds", s);
    return text;
  }

private:
  std::size_t total_;
  std::string what_;
  std::size_t first_;
  double seconds_left_;
  std::chrono::steady_clock::time_point start_;
  bool terminal_;
  std::size_t last_tenth_ = std::size_t (-1);
  double last_print_ = 0.0;  // seconds since start
};

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
