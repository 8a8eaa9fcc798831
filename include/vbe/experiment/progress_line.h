#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace vbe
{
  /**
   * @brief The progress of a run on one line: the simulated time reached,
   * steps per second and the estimated wall time to the end time, at most
   * every 'Output/Progress interval' seconds.
   *
   * On a terminal the line stays at the bottom of the screen and is
   * rewritten in place ('\r'); whatever else the run prints is written
   * above it (call clear() first). Elsewhere (a log file, a pipe) each
   * report is a plain line, at most every 6 intervals (30 s by default):
   * a log keeps every line, so it gets fewer of them. The rates are
   * averages since the ProgressLine was made (a resumed run: since the
   * resume), so that the estimate does not jump with one slow step.
   */
  class ProgressLine
  {
  public:
    /** Reports to @p out if @p enabled and @p interval > 0; the run
     * starts at simulated time @p start_time and ends at @p end_time. */
    ProgressLine(std::ostream &out,
                 bool          enabled,
                 double        interval,
                 double        start_time,
                 double        end_time);

    /** After an accepted step: a report if one is due. */
    void
    update(double time, unsigned int steps_taken);

    /** Removes the line from a terminal before other output. */
    void
    clear();

    /** At the end: the last report, if any was made (so a short run
     * stays silent), ended by a newline. */
    void
    finish(double time, unsigned int steps_taken);

  private:
    using Clock = std::chrono::steady_clock;

    /** The report's text: "progress: t = ... s of ... s (..%), ...". */
    std::string
    text(double time, unsigned int steps_taken) const;

    void
    print(double time, unsigned int steps_taken);

    std::ostream           &out;
    const bool              enabled;
    const bool              terminal;
    const double            interval; // seconds between reports
    const double            start_time, end_time;
    const Clock::time_point start = Clock::now();
    Clock::time_point       last_report = start;
    unsigned int            last_steps = 0; // of the last report
    bool                    reported = false; // any report so far
    bool                    showing  = false; // a line on the terminal
  };
} // namespace vbe
