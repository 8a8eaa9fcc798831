#pragma once

#include <stdexcept>
#include <string>

namespace vbe
{
  /**
   * @brief A user error in a scene: bad parameter, missing file, mesh that
   * does not match the scene. The message is one line naming the file, the
   * entry and the reason; `vbe` prints it and exits nonzero.
   */
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &file,
               const std::string &entry,
               const std::string &reason)
      : std::runtime_error(printable(
          file + ": " + (entry.empty() ? "" : entry + ": ") + reason))
    {}

  private:
    // A message may quote a line of a damaged file: control bytes become
    // '?', so that it stays one line and cannot drive the terminal.
    static std::string
    printable(std::string text)
    {
      for (char &c : text)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
          c = '?';
      return text;
    }
  };

  /** The reason an exception carries, on one line (deal.II's print_info). */
  std::string
  exception_message(const std::exception &e);
} // namespace vbe
