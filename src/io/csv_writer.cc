#include <vbe/io/csv_writer.h>
#include <vbe/io/output_error.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace vbe
{
  CsvWriter::CsvWriter(const std::string              &path,
                       const std::vector<std::string> &columns,
                       const bool                      active)
    : file(path)
    , n_columns(columns.size())
  {
    if (!active)
      return;
    out.open(path);
    if (!out)
      throw OutputError("cannot write " + path);
    row(columns);
    if (failed)
      throw OutputError("cannot write " + path);
  }

  CsvWriter
  CsvWriter::resume(const std::string   &path,
                    const std::size_t    n_columns,
                    const bool           active,
                    const std::uintmax_t bytes)
  {
    CsvWriter csv;
    csv.file      = path;
    csv.n_columns = n_columns;
    if (!active)
      return csv;
    std::error_code error;
    std::filesystem::resize_file(path, bytes, error);
    csv.out.open(path, std::ios::app);
    if (error || !csv.out)
      throw OutputError("cannot continue " + path);
    csv.n_bytes = bytes;
    return csv;
  }

  void
  CsvWriter::row(const std::vector<std::string> &cells)
  {
    if (!out.is_open())
      return;
    if (cells.size() != n_columns)
      throw std::logic_error("CSV row has the wrong number of cells");
    std::string line;
    for (std::size_t i = 0; i < cells.size(); ++i)
      line += (i ? "," : "") + cells[i];
    line += '\n';
    out.write(line.data(), static_cast<std::streamsize>(line.size()));
    out.flush();
    failed = failed || !out;
    n_bytes += line.size();
  }

  std::string
  CsvWriter::number(const double value)
  {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.12g", value);
    return buffer;
  }
} // namespace vbe
