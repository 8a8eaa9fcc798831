#pragma once

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief What a section's parse_parameters needs to know beyond its own
   * entries: the file (for one-line errors) and the scene's dimension (for
   * entries whose length or variables follow it).
   */
  struct ParseContext
  {
    std::string  file;
    unsigned int dimension = 3;

    /** "x,y" or "x,y,z": the variables of a field expression. */
    std::string
    space_variables() const;

    /** space_variables() with ",t" appended. */
    std::string
    space_time_variables() const;

    /** Throws InputError(file, entry, reason). */
    [[noreturn]] void
    fail(const std::string &entry, const std::string &reason) const;
  };

  /** "0; 0" (dimension 2) or "0; 0; 0": the default of vector expressions. */
  std::string
  zero_expressions(unsigned int dimension);

  /** "0, 0" (dimension 2) or "0, 0, 0": the default of vector numbers. */
  std::string
  zero_numbers(unsigned int dimension);

  /**
   * The one rule for relative paths in a scene (doc/parameters.md, top): a
   * relative @p path, read or written, is relative to the folder of
   * @p scene_file, so that a scene means the same files from wherever it
   * is run. Absolute paths and empty ones are returned unchanged.
   */
  std::string
  resolve_scene_path(const std::string &scene_file, const std::string &path);

  /** "1, 2.5, 3" as numbers; throws on a non-number. */
  std::vector<double>
  parse_doubles(const std::string &text);

  /** "0, 3" as ids (patterns have checked the range). */
  template <typename Id>
  std::vector<Id>
  parse_ids(const std::string &text)
  {
    std::vector<Id> ids;
    for (const int i : dealii::Utilities::string_to_int(
           dealii::Utilities::split_string_list(text, ',')))
      ids.push_back(static_cast<Id>(i));
    return ids;
  }

  /**
   * Checks that @p expressions are @p n_components (0: context.dimension)
   * muparser expressions in @p variables, evaluating each once, so that a
   * run never starts on an expression it cannot evaluate. Throws InputError
   * naming @p entry.
   */
  void
  check_expressions(const ParseContext &context,
                    const std::string  &entry,
                    const std::string  &expressions,
                    const std::string  &variables,
                    unsigned int        n_components = 0);

  /** Whether muparser text names the variable t (not inside a longer
   * name such as 'theta'): a time-dependent load or obstacle. */
  bool
  mentions_time(const std::string &expressions);

  /**
   * Runs @p body inside the subsection path @p path of @p prm and leaves
   * it again, also when @p body throws.
   */
  template <typename Body>
  void
  in_subsection(dealii::ParameterHandler &prm,
                const std::string        &path,
                const Body               &body)
  {
    prm.enter_subsection(path);
    try
      {
        body();
      }
    catch (...)
      {
        prm.leave_subsection();
        throw;
      }
    prm.leave_subsection();
  }
} // namespace vbe
