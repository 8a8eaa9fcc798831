#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace vbe
{
  /**
   * @brief Checks every "subsection" and "set" of a parameter file against
   * what @p prm declares, before deal.II parses it, so that a misspelled
   * name is one line naming the file, the path, the line and the nearest
   * declared name ("did you mean 'Young's modulus'?") instead of deal.II's
   * "No entry with name <...> was declared in the current subsection".
   * Throws InputError; a file that only uses declared names passes.
   *
   * @param file_name the file, for the message
   * @param text its contents
   * @param prm the handler with every entry declared (nothing parsed yet)
   */
  void
  check_declared_names(const std::string              &file_name,
                       const std::string              &text,
                       const dealii::ParameterHandler &prm);

  /** The edit distance of @p a and @p b, ignoring case (for suggestions). */
  unsigned int
  edit_distance(const std::string &a, const std::string &b);
} // namespace vbe
