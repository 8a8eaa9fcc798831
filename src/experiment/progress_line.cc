#include <vbe/experiment/progress_line.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace vbe
{
  namespace
  {
    // Lines of a log are kept: this many intervals between them.
    constexpr double log_interval_factor = 6.0;

    // 5025 s -> "5025 s (1:23:45)": the number for scripts, the clock
    // reading for people.
    std::string
    duration(const double seconds)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(seconds < 10 ? 1 : 0) << seconds
        << " s";
      if (seconds >= 60)
        {
          const long total = std::lround(seconds);
          char       clock[32];
          std::snprintf(clock, sizeof(clock), " (%ld:%02ld:%02ld)",
                        total / 3600, total / 60 % 60, total % 60);
          s << clock;
        }
      return s.str();
    }
  } // namespace

  ProgressLine::ProgressLine(std::ostream &out,
                             const bool    enabled,
                             const double  interval,
                             const double  start_time,
                             const double  end_time)
    : out(out)
    , enabled(enabled && interval > 0)
    , terminal(isatty(fileno(stdout)) != 0)
    , interval(terminal ? interval : log_interval_factor * interval)
    , start_time(start_time)
    , end_time(end_time)
  {}

  std::string
  ProgressLine::text(const double time, const unsigned int steps_taken) const
  {
    const double wall =
      std::chrono::duration<double>(Clock::now() - start).count();
    const double simulated = time - start_time;
    // Remaining simulated time at the mean simulated speed so far.
    const double remaining =
      simulated > 0 ? std::max(0.0, end_time - time) * wall / simulated : 0.0;
    std::ostringstream s;
    s << "vbe: progress: t = " << std::setprecision(6) << time << " s of "
      << end_time << " s (" << std::fixed << std::setprecision(1)
      << 100.0 * time / end_time << "%), " << std::setprecision(2)
      << (wall > 0 ? steps_taken / wall : 0.0) << " steps/s, "
      << duration(remaining) << " to the end";
    return s.str();
  }

  void
  ProgressLine::print(const double time, const unsigned int steps_taken)
  {
    if (terminal)
      {
        // Erase the previous report, leave the cursor on this one.
        out << "\r\033[K" << text(time, steps_taken) << std::flush;
        showing = true;
      }
    else
      out << text(time, steps_taken) << std::endl;
    reported    = true;
    last_report = Clock::now();
    last_steps  = steps_taken;
  }

  void
  ProgressLine::update(const double time, const unsigned int steps_taken)
  {
    if (!enabled)
      return;
    const double since_last =
      std::chrono::duration<double>(Clock::now() - last_report).count();
    // On a terminal, a line cleared for the step's lines comes back at
    // once (below them), with the numbers of now.
    if (since_last >= interval || (terminal && reported && !showing))
      print(time, steps_taken);
  }

  void
  ProgressLine::clear()
  {
    if (showing)
      out << "\r\033[K" << std::flush;
    showing = false;
  }

  void
  ProgressLine::finish(const double time, const unsigned int steps_taken)
  {
    if (!enabled || !reported)
      return;
    // Unless the last step's report is the last one already.
    if (steps_taken != last_steps || (terminal && !showing))
      print(time, steps_taken);
    if (terminal)
      out << std::endl;
    showing = false;
  }
} // namespace vbe
