#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief A CSV file with a fixed header, written by one rank (the others
   * hold a closed writer and ignore rows). Each row goes out in one write
   * and is flushed at once, so that a run that stops early, or is killed,
   * keeps every finished step and no partial row. A row that cannot be
   * written (full disk) turns good() false.
   */
  class CsvWriter
  {
  public:
    CsvWriter() = default;
    CsvWriter(const std::string &path, const std::vector<std::string> &columns,
              bool active);

    /** Continues the file at @p path after its first @p bytes (its size at
     * a checkpoint): what a killed run wrote after them is dropped. */
    static CsvWriter
    resume(const std::string &path, std::size_t n_columns, bool active,
           std::uintmax_t bytes);

    /** One row of numbers or words, in the order of the columns. */
    void
    row(const std::vector<std::string> &cells);

    /** Formats a number with enough digits to compare runs. */
    static std::string
    number(double value);

    /** False once a row could not be written; path() names the file. */
    bool
    good() const
    {
      return !failed;
    }
    const std::string &
    path() const
    {
      return file;
    }
    /** Bytes in the file so far (header and rows). */
    std::uintmax_t
    size() const
    {
      return n_bytes;
    }

  private:
    std::ofstream out;
    std::string   file;
    std::size_t   n_columns = 0;
    bool          failed    = false;
    std::uintmax_t n_bytes  = 0;
  };
} // namespace vbe
