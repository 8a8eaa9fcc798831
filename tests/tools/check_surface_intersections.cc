// The independent intersection oracle for whole scenes (issue 24): reads
// the contact_surface-<step>.vtp files a run writes (its triangles as the
// contact term sees them, at the state of that step) and asks CGAL's
// Polygon Mesh Processing whether any two triangles intersect, within a
// body or between bodies. Prints one line per file; exit code 1 if any
// surface intersects, 2 if a file cannot be read.
//
//   check_surface_intersections contact_surface-00001.vtp ...

#include "cgal_surface_check.h"

#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace
{
  // The text between the DataArray start tag after @p marker and its end.
  std::string
  data_array_after(const std::string &xml, const std::string &marker)
  {
    const auto at    = xml.find(marker);
    const auto array = at == std::string::npos ? at : xml.find("<DataArray", at);
    const auto open  = array == std::string::npos ? array : xml.find('>', array);
    const auto close = open == std::string::npos ? open :
                                                   xml.find("</DataArray>", open);
    if (close == std::string::npos)
      throw std::runtime_error("no " + marker);
    return xml.substr(open + 1, close - open - 1);
  }

  bool
  read_surface(const std::string          &file,
               vbe::ContactSurface<3>      &surface,
               std::vector<dealii::Point<3>> &x)
  {
    std::ifstream in(file);
    if (!in)
      return false;
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string xml = buffer.str();
    std::istringstream points(
      data_array_after(xml, "<Points>")),
      cells(data_array_after(xml, "<Polys>"));
    double a, b, c;
    while (points >> a >> b >> c)
      x.emplace_back(a, b, c);
    unsigned int i, j, k;
    while (cells >> i >> j >> k)
      {
        if (i >= x.size() || j >= x.size() || k >= x.size())
          return false;
        surface.faces.push_back({i, j, k});
      }
    surface.vertices.resize(x.size());
    return !surface.faces.empty();
  }
} // namespace

int
main(int argc, char **argv)
{
  int status = 0;
  for (int f = 1; f < argc; ++f)
    {
      vbe::ContactSurface<3>        surface;
      std::vector<dealii::Point<3>> x;
      try
        {
          if (!read_surface(argv[f], surface, x))
            {
              std::cout << argv[f] << ": unreadable\n";
              return 2;
            }
        }
      catch (const std::exception &e)
        {
          std::cout << argv[f] << ": unreadable (" << e.what() << ")\n";
          return 2;
        }
      const bool hit = vbe_test::surface_self_intersects(surface, x);
      std::cout << argv[f] << ": " << surface.faces.size() << " triangles, "
                << (hit ? "INTERSECTING" : "no intersection") << '\n';
      if (hit)
        status = 1;
    }
  return status;
}
