#include <vbe/base/declared_names.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace vbe
{
  unsigned int
  edit_distance(const std::string &a, const std::string &b)
  {
    std::vector<unsigned int> row(b.size() + 1);
    for (unsigned int j = 0; j <= b.size(); ++j)
      row[j] = j;
    for (unsigned int i = 1; i <= a.size(); ++i)
      {
        unsigned int diagonal = row[0];
        row[0]                = i;
        for (unsigned int j = 1; j <= b.size(); ++j)
          {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            const unsigned int next =
              std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = row[j];
            row[j]   = next;
          }
      }
    return row[b.size()];
  }

  namespace
  {
    // Per subsection path ("" for the top, "A/B" below): the declared
    // entries and subsections.
    struct DeclaredNames
    {
      std::map<std::string, std::set<std::string>> entries, subsections;
    };

    std::string
    joined(const std::vector<std::string> &path)
    {
      std::string out;
      for (const auto &p : path)
        out += (out.empty() ? "" : "/") + p;
      return out;
    }

    // A name as deal.II compares it: tabs and runs of blanks are one blank.
    std::string
    normalized(const std::string &name)
    {
      std::string out;
      for (const char c : dealii::Utilities::trim(name))
        {
          const char blank = (c == '\t') ? ' ' : c;
          if (!(blank == ' ' && !out.empty() && out.back() == ' '))
            out += blank;
        }
      return out;
    }

    // A file's lines without comments, with "\" continuations joined.
    std::vector<std::pair<unsigned int, std::string>>
    logical_lines(const std::string &text)
    {
      std::vector<std::pair<unsigned int, std::string>> lines;
      std::istringstream in(text);
      std::string        line, pending;
      unsigned int       number = 0, first = 0;
      while (std::getline(in, line))
        {
          ++number;
          const auto hash = line.find('#');
          if (hash != std::string::npos)
            line.erase(hash);
          if (pending.empty())
            first = number;
          line = dealii::Utilities::trim(line);
          if (!line.empty() && line.back() == '\\')
            {
              pending += line.substr(0, line.size() - 1) + " ";
              continue;
            }
          lines.emplace_back(first, normalized(pending + line));
          pending.clear();
        }
      return lines;
    }

    // Which names the handler declares, read from its own listing.
    DeclaredNames
    declared_names(const dealii::ParameterHandler &prm)
    {
      std::ostringstream listing;
      prm.print_parameters(listing, dealii::ParameterHandler::ShortPRM);
      DeclaredNames            names;
      std::vector<std::string> path;
      for (const auto &[number, line] : logical_lines(listing.str()))
        {
          if (line.rfind("subsection ", 0) == 0)
            {
              const std::string name = normalized(line.substr(11));
              names.subsections[joined(path)].insert(name);
              path.push_back(name);
            }
          else if (line == "end" && !path.empty())
            path.pop_back();
          else if (line.rfind("set ", 0) == 0)
            names.entries[joined(path)].insert(
              normalized(line.substr(4, line.find('=') - 4)));
        }
      return names;
    }

    // "; did you mean 'X'?" for the nearest of @p candidates, if near.
    std::string
    suggestion(const std::string &name, const std::set<std::string> &candidates)
    {
      std::string  best;
      unsigned int best_distance = ~0u;
      for (const auto &c : candidates)
        {
          const unsigned int d = edit_distance(name, c);
          if (d < best_distance)
            {
              best          = c;
              best_distance = d;
            }
        }
      const unsigned int near = std::max<unsigned int>(2, name.size() / 3);
      return best_distance <= near ? "; did you mean '" + best + "'?" : "";
    }

    std::string
    where(const std::vector<std::string> &path)
    {
      return path.empty() ? "at the top level" :
                            "in subsection '" + joined(path) + "'";
    }
  } // namespace

  void
  check_declared_names(const std::string              &file_name,
                       const std::string              &text,
                       const dealii::ParameterHandler &prm)
  {
    DeclaredNames            names = declared_names(prm);
    std::vector<std::string> path;
    for (const auto &[number, line] : logical_lines(text))
      {
        const std::string at = "line " + std::to_string(number) + ": ";
        if (line.rfind("subsection ", 0) == 0)
          {
            const std::string name = normalized(line.substr(11));
            const auto &known = names.subsections[joined(path)];
            if (known.count(name) == 0)
              throw InputError(file_name,
                               joined(path) + (path.empty() ? "" : "/") + name,
                               at + "no subsection '" + name +
                                 "' is declared " + where(path) +
                                 suggestion(name, known));
            path.push_back(name);
          }
        else if (line == "end")
          {
            if (path.empty())
              throw InputError(file_name, "", at + "'end' without a subsection");
            path.pop_back();
          }
        else if (line.rfind("set ", 0) == 0 && line.find('=') != std::string::npos)
          {
            const std::string name =
              normalized(line.substr(4, line.find('=') - 4));
            const auto &known = names.entries[joined(path)];
            if (known.count(name) == 0)
              throw InputError(file_name,
                               joined(path) + (path.empty() ? "" : "/") + name,
                               at + "no entry '" + name + "' is declared " +
                                 where(path) + suggestion(name, known));
          }
      }
  }
} // namespace vbe
