#include <vbe/base/input_error.h>
#include <vbe/base/parameter_tools.h>

#include <filesystem>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/types.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <iostream>
#include <regex>
#include <sstream>

namespace vbe
{
  std::string
  ParseContext::space_variables() const
  {
    return dimension == 2 ? "x,y" : "x,y,z";
  }

  std::string
  ParseContext::space_time_variables() const
  {
    return space_variables() + ",t";
  }

  void
  ParseContext::fail(const std::string &entry, const std::string &reason) const
  {
    throw InputError(file, entry, reason);
  }

  std::string
  zero_expressions(const unsigned int dimension)
  {
    return dimension == 2 ? "0; 0" : "0; 0; 0";
  }

  std::string
  zero_numbers(const unsigned int dimension)
  {
    return dimension == 2 ? "0, 0" : "0, 0, 0";
  }

  std::string
  resolve_scene_path(const std::string &scene_file, const std::string &path)
  {
    const std::filesystem::path p(path);
    if (path.empty() || p.is_absolute())
      return path;
    // Absolute, so that the path survives being handed to another run
    // (an experiment's runs get their folders as --set values).
    return std::filesystem::absolute(
             std::filesystem::path(scene_file).parent_path() / p)
      .lexically_normal()
      .string();
  }

  std::vector<double>
  parse_doubles(const std::string &text)
  {
    return dealii::Utilities::string_to_double(
      dealii::Utilities::split_string_list(text, ','));
  }

  namespace
  {
    // Parses @p expressions as a scene's fields are parsed (pi defined, t
    // a time variable if listed); throws what the parser throws.
    template <int dim>
    void
    parse_and_evaluate(const std::string &expressions,
                       const std::string &variables,
                       const unsigned int n_components)
    {
      dealii::FunctionParser<dim> f(n_components);
      f.initialize(variables,
                   expressions,
                   {{"pi", M_PI}},
                   variables.find('t') != std::string::npos);
      // FunctionParser parses lazily: evaluate every component once.
      dealii::Point<dim> p;
      for (unsigned int c = 0; c < n_components; ++c)
        f.value(p, c);
    }

    // Which component fails, parsed alone, so that the parser's position
    // refers to that component and not to the whole entry.
    template <int dim>
    std::string
    failing_component(const std::string &expressions,
                      const std::string &variables,
                      const unsigned int n_components,
                      const std::string &whole_message)
    {
      const auto parts = dealii::Utilities::split_string_list(expressions, ';');
      if (parts.size() != n_components)
        return whole_message; // the count is what is wrong
      for (unsigned int c = 0; c < n_components; ++c)
        try
          {
            parse_and_evaluate<dim>(parts[c], variables, 1);
          }
        catch (const std::exception &e)
          {
            std::string why = exception_message(e);
            const auto  said = why.find("The parser said: ");
            if (said != std::string::npos)
              why = why.substr(said + 17);
            return "component " + std::to_string(c + 1) + " of " +
                   std::to_string(n_components) + " ('" + parts[c] +
                   "'): " + why;
          }
      return whole_message;
    }

    template <int dim>
    void
    check_expressions_in_dim(const ParseContext &context,
                             const std::string  &entry,
                             const std::string  &expressions,
                             const std::string  &variables,
                             const unsigned int  n_components)
    {
      // muparser writes its diagnosis to std::cerr before deal.II throws:
      // keep it, and report it in our one line instead.
      std::ostringstream parser_output;
      struct RestoreCerr
      {
        std::streambuf *previous;
        ~RestoreCerr()
        {
          std::cerr.rdbuf(previous);
        }
      } restore{std::cerr.rdbuf(parser_output.rdbuf())};
      try
        {
          parse_and_evaluate<dim>(expressions, variables, n_components);
        }
      catch (const std::exception &e)
        {
          context.fail(entry,
                       "needs " + std::to_string(n_components) +
                         (n_components == 1 ?
                            " expression" :
                            " expressions separated by ';'") +
                         " in the variables " + variables + " (and pi): " +
                         failing_component<dim>(expressions,
                                                variables,
                                                n_components,
                                                exception_message(e)));
        }
    }
  } // namespace

  bool
  mentions_time(const std::string &expressions)
  {
    static const std::regex t("(^|[^A-Za-z0-9_])t($|[^A-Za-z0-9_])");
    return std::regex_search(expressions, t);
  }

  void
  check_expressions(const ParseContext &context,
                    const std::string  &entry,
                    const std::string  &expressions,
                    const std::string  &variables,
                    const unsigned int  n_components)
  {
    const unsigned int n = n_components > 0 ? n_components : context.dimension;
    if (context.dimension == 2)
      check_expressions_in_dim<2>(context, entry, expressions, variables, n);
    else
      check_expressions_in_dim<3>(context, entry, expressions, variables, n);
  }
} // namespace vbe
