#pragma once

#include <fstream>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief A CSV file with a fixed header, written by one rank (the others
   * hold a closed writer and ignore rows). Rows are flushed at once so that
   * a run that stops early keeps every finished step.
   */
  class CsvWriter
  {
  public:
    CsvWriter() = default;
    CsvWriter(const std::string &path, const std::vector<std::string> &columns,
              bool active);

    /** One row of numbers or words, in the order of the columns. */
    void
    row(const std::vector<std::string> &cells);

    /** Formats a number with enough digits to compare runs. */
    static std::string
    number(double value);

  private:
    std::ofstream out;
    std::size_t   n_columns = 0;
  };
} // namespace vbe
