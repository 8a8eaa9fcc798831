#include <vbe/io/contact_surface_writer.h>

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace vbe
{
  template <int dim>
  void
  write_contact_surface(const ContactSurface<dim>             &surface,
                        const std::vector<dealii::Point<dim>> &x,
                        const std::string                     &filename)
  {
    std::ofstream out(filename);
    if (!out)
      throw std::runtime_error("cannot write " + filename);
    const std::size_t n_cells = surface.faces.size();
    out << "<?xml version=\"1.0\"?>\n"
        << "<VTKFile type=\"PolyData\" version=\"0.1\">\n<PolyData>\n"
        << "<Piece NumberOfPoints=\"" << x.size() << "\" NumberOfPolys=\""
        << (dim == 3 ? n_cells : 0) << "\" NumberOfLines=\""
        << (dim == 2 ? n_cells : 0) << "\">\n"
        << "<PointData Scalars=\"body\">\n"
        << "<DataArray type=\"Int32\" Name=\"body\" format=\"ascii\">\n";
    // The body as connected_bodies numbers it (Mesh/Bodies' order), as in
    // body_forces.csv; a surface made by hand may only have components.
    for (const auto c : surface.body.empty() ? surface.component : surface.body)
      out << c << '\n';
    out << "</DataArray>\n</PointData>\n<Points>\n"
        << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
           "format=\"ascii\">\n"
        << std::setprecision(17);
    for (const auto &p : x)
      out << p[0] << ' ' << p[1] << ' ' << (dim == 3 ? p[dim - 1] : 0.0)
          << '\n';
    out << "</DataArray>\n</Points>\n" << (dim == 3 ? "<Polys>\n" : "<Lines>\n")
        << "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto &f : surface.faces)
      {
        for (const auto v : f)
          out << v << ' ';
        out << '\n';
      }
    out << "</DataArray>\n"
        << "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t k = 1; k <= n_cells; ++k)
      out << k * dim << '\n';
    out << "</DataArray>\n" << (dim == 3 ? "</Polys>\n" : "</Lines>\n")
        << "</Piece>\n</PolyData>\n</VTKFile>\n";
    if (!out)
      throw std::runtime_error("cannot write " + filename);
  }

  template void
  write_contact_surface(const ContactSurface<2> &,
                        const std::vector<dealii::Point<2>> &,
                        const std::string &);
  template void
  write_contact_surface(const ContactSurface<3> &,
                        const std::vector<dealii::Point<3>> &,
                        const std::string &);
} // namespace vbe
