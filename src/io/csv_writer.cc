#include <vbe/io/csv_writer.h>

#include <cstdio>
#include <stdexcept>

namespace vbe
{
  CsvWriter::CsvWriter(const std::string              &path,
                       const std::vector<std::string> &columns,
                       const bool                      active)
    : n_columns(columns.size())
  {
    if (!active)
      return;
    out.open(path);
    if (!out)
      throw std::runtime_error("cannot write " + path);
    for (std::size_t i = 0; i < columns.size(); ++i)
      out << (i ? "," : "") << columns[i];
    out << '\n' << std::flush;
  }

  void
  CsvWriter::row(const std::vector<std::string> &cells)
  {
    if (!out.is_open())
      return;
    if (cells.size() != n_columns)
      throw std::logic_error("CSV row has the wrong number of cells");
    for (std::size_t i = 0; i < cells.size(); ++i)
      out << (i ? "," : "") << cells[i];
    out << '\n' << std::flush;
  }

  std::string
  CsvWriter::number(const double value)
  {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.12g", value);
    return buffer;
  }
} // namespace vbe
