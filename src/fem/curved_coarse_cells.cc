#include <vbe/fem/coarse_cell_maps.h>
#include <vbe/fem/curved_coarse_cells.h>

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_tools.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_in.h>

#include <array>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    using NodeId = unsigned long;

    // gmsh's second-order element types (format 2.2): the first-order type
    // of their corners and how many corners lead their node list.
    struct Corners
    {
      int          linear_type;
      unsigned int n_corners;
    };
    const std::map<int, Corners> second_order_types = {
      {8, {1, 2}},   // 3-node line
      {9, {2, 3}},   // 6-node triangle
      {10, {3, 4}},  // 9-node quadrilateral
      {11, {4, 4}},  // 10-node tetrahedron
      {12, {5, 8}}}; // 27-node hexahedron
    // Serendipity elements have no inner nodes: FE_Q cannot carry them.
    const std::map<int, std::string> refused_types = {
      {16, "8-node quadrilaterals"},
      {17, "20-node hexahedra"},
      {18, "15-node prisms"},
      {19, "14-node pyramids"}};

    // The nodes of a second-order mesh: positions and each cell's list.
    struct SecondOrderNodes
    {
      std::map<NodeId, std::array<double, 3>>         position;
      std::map<std::array<double, 3>, NodeId>         at;
      std::map<std::vector<NodeId>, std::vector<NodeId>> cell_nodes; // by sorted corners
      bool                                            second_order = false;
    };

    std::string
    section_name(const std::string &line)
    {
      return line.substr(0, line.find_last_not_of(" \r") + 1);
    }

    // One $Elements line with its element made first order (recorded in
    // @p nodes if it is a cell of @p dim).
    std::string
    linear_element(const std::string &line,
                   const unsigned int dim,
                   SecondOrderNodes  &nodes)
    {
      std::istringstream in(line);
      long               id = 0, n_tags = 0;
      int                type = 0;
      in >> id >> type >> n_tags;
      if (refused_types.count(type))
        throw std::runtime_error("it has " + refused_types.at(type) +
                                 " (incomplete second order), which vbe "
                                 "cannot use; mesh with "
                                 "Mesh.SecondOrderIncomplete = 0");
      const auto kind = second_order_types.find(type);
      if (kind == second_order_types.end())
        return line;
      const bool cell = (dim == 2 && (type == 9 || type == 10)) ||
                        (dim == 3 && (type == 11 || type == 12));
      nodes.second_order = true;
      std::ostringstream out;
      out << id << ' ' << kind->second.linear_type << ' ' << n_tags;
      for (long t = 0; t < n_tags; ++t)
        {
          long tag = 0;
          in >> tag;
          out << ' ' << tag;
        }
      std::vector<NodeId> all;
      NodeId              node = 0;
      while (in >> node)
        all.push_back(node);
      if (all.size() < kind->second.n_corners)
        throw std::runtime_error("element " + std::to_string(id) +
                                 " has too few nodes");
      for (unsigned int c = 0; c < kind->second.n_corners; ++c)
        out << ' ' << all[c];
      if (cell)
        {
          std::vector<NodeId> corners(all.begin(),
                                      all.begin() + kind->second.n_corners);
          std::sort(corners.begin(), corners.end());
          nodes.cell_nodes[corners] = all;
        }
      return out.str();
    }

    // The mesh with every element first order; the nodes in @p nodes.
    std::string
    linearize(const std::string &text, const unsigned int dim,
              SecondOrderNodes &nodes)
    {
      std::istringstream in(text);
      std::ostringstream out;
      std::string        line, section;
      bool               version_2 = false, counted = false;
      while (std::getline(in, line))
        {
          const std::string name = section_name(line);
          if (!name.empty() && name[0] == '$')
            {
              section = name;
              counted = false;
              out << line << '\n';
              continue;
            }
          if (section == "$MeshFormat")
            version_2 = version_2 || line.rfind("2", 0) == 0;
          if (!version_2 || counted == false)
            {
              counted = section == "$Nodes" || section == "$Elements";
              out << line << '\n';
              continue;
            }
          if (section == "$Nodes")
            {
              std::istringstream  fields(line);
              NodeId              id = 0;
              std::array<double, 3> x{{0, 0, 0}};
              fields >> id >> x[0] >> x[1] >> x[2];
              nodes.position[id] = x;
              std::array<double, 3> key = x;
              for (unsigned int d = dim; d < 3; ++d)
                key[d] = 0; // GridIn keeps dim coordinates
              nodes.at[key] = id;
              out << line << '\n';
            }
          else if (section == "$Elements")
            out << linear_element(line, dim, nodes) << '\n';
          else
            out << line << '\n';
        }
      return out.str();
    }

    // Each coarse cell's gmsh nodes in FE_Q(2)'s order: the node nearest
    // to each support point of the straight cell (the curved position is a
    // fraction of a cell from the straight one); a bijection or an error.
    template <int dim>
    void
    match_nodes(const dealii::Triangulation<dim> &triangulation,
                const SecondOrderNodes           &nodes,
                CurvedCoarseCells<dim>           &curved)
    {
      const bool simplex = triangulation.all_reference_cells_are_simplex();
      const std::unique_ptr<dealii::FiniteElement<dim>> fe =
        simplex ? std::unique_ptr<dealii::FiniteElement<dim>>(
                    new dealii::FE_SimplexP<dim>(2)) :
                  std::make_unique<dealii::FE_Q<dim>>(2);
      const std::unique_ptr<dealii::FiniteElement<dim>> linear =
        simplex ? std::unique_ptr<dealii::FiniteElement<dim>>(
                    new dealii::FE_SimplexP<dim>(1)) :
                  std::make_unique<dealii::FE_Q<dim>>(1);
      // The straight cell's point at unit point xi (vertex v is dof v).
      const auto straight = [&](const auto &cell, const dealii::Point<dim> &xi) {
        dealii::Point<dim> x;
        for (const unsigned int v : cell->vertex_indices())
          x += linear->shape_value(v, xi) * cell->vertex(v);
        return x;
      };
      curved.degree  = 2;
      curved.simplex = simplex;
      curved.support_points.resize(triangulation.n_cells(0));
      for (const auto &cell : triangulation.cell_iterators_on_level(0))
        {
          std::vector<NodeId> corners;
          for (const unsigned int v : cell->vertex_indices())
            {
              std::array<double, 3> key{{0, 0, 0}};
              for (unsigned int d = 0; d < dim; ++d)
                key[d] = cell->vertex(v)[d];
              corners.push_back(nodes.at.at(key));
            }
          std::sort(corners.begin(), corners.end());
          const auto &all = nodes.cell_nodes.at(corners);
          auto       &points = curved.support_points[cell->index()];
          points.assign(fe->n_dofs_per_cell(), dealii::Point<dim>());
          if (all.size() != points.size())
            throw std::runtime_error("a second-order cell has " +
                                     std::to_string(all.size()) +
                                     " nodes, not " +
                                     std::to_string(points.size()));
          std::vector<bool> taken(points.size(), false);
          for (const NodeId node : all)
            {
              dealii::Point<dim> x;
              for (unsigned int d = 0; d < dim; ++d)
                x[d] = nodes.position.at(node)[d];
              unsigned int nearest = 0;
              double       best    = std::numeric_limits<double>::max();
              for (unsigned int k = 0; k < points.size(); ++k)
                {
                  const double distance = x.distance(
                    straight(cell, fe->get_unit_support_points()[k]));
                  if (distance < best)
                    {
                      best    = distance;
                      nearest = k;
                    }
                }
              if (taken[nearest])
                throw std::runtime_error(
                  "the nodes of the second-order cell around " +
                  std::to_string(cell->center()[0]) + ", " +
                  std::to_string(cell->center()[1]) +
                  " cannot be matched to its straight cell (too curved)");
              taken[nearest]  = true;
              points[nearest] = x;
            }
        }
    }
  } // namespace

  template <int dim>
  void
  read_msh_text(const std::string          &text,
                dealii::Triangulation<dim> &triangulation,
                CurvedCoarseCells<dim>     *curved)
  {
    SecondOrderNodes   nodes;
    std::istringstream linear(linearize(text, dim, nodes));
    dealii::GridIn<dim> grid_in;
    grid_in.attach_triangulation(triangulation);
    grid_in.read_msh(linear);
    if (nodes.second_order && curved != nullptr)
      match_nodes(triangulation, nodes, *curved);
  }

  template <int dim>
  std::unique_ptr<const dealii::Mapping<dim>>
  make_curved_mapping(dealii::Triangulation<dim>   &triangulation,
                      const CurvedCoarseCells<dim> &curved,
                      const unsigned int            degree)
  {
    const dealii::FE_Q<dim>      fe(curved.degree);
    const dealii::MappingQ1<dim> straight;
    // The coarse cell's map at unit point @p xi of @p cell (straight).
    const auto curved_point = [&](const auto &cell, const dealii::Point<dim> &xi) {
      const auto               coarse    = coarse_ancestor(cell);
      const dealii::Point<dim> xi_coarse =
        cell->level() == 0 ?
          xi :
          straight.transform_real_to_unit_cell(
            coarse, straight.transform_unit_to_real_cell(cell, xi));
      return coarse_map_point(curved, fe, coarse, xi_coarse);
    };
    // MappingQ's support points: Gauss-Lobatto points, hierarchic order.
    std::unique_ptr<const dealii::Mapping<dim>> mapping;
    if (degree < 2)
      mapping = std::make_unique<dealii::MappingQ1<dim>>();
    else
      {
        const dealii::QGaussLobatto<dim> lobatto(degree + 1);
        std::vector<dealii::Point<dim>>  unit_points;
        for (const unsigned int i :
             dealii::FETools::hierarchic_to_lexicographic_numbering<dim>(
               degree))
          unit_points.push_back(lobatto.point(i));
        auto cache = std::make_unique<dealii::MappingQCache<dim>>(degree);
        cache->initialize(triangulation, [&](const auto &cell) {
          std::vector<dealii::Point<dim>> points;
          for (const auto &xi : unit_points)
            points.push_back(curved_point(cell, xi));
          return points;
        });
        mapping = std::move(cache);
      }
    // The vertices last: the maps above read the straight children.
    std::map<unsigned int, dealii::Point<dim>> moved;
    for (const auto &cell : triangulation.cell_iterators())
      if (cell->level() > 0)
        for (const unsigned int v : cell->vertex_indices())
          moved[cell->vertex_index(v)] = curved_point(
            cell, dealii::GeometryInfo<dim>::unit_cell_vertex(v));
    move_vertices(triangulation, moved);
    return mapping;
  }

  template void
  read_msh_text<2>(const std::string &, dealii::Triangulation<2> &,
                   CurvedCoarseCells<2> *);
  template void
  read_msh_text<3>(const std::string &, dealii::Triangulation<3> &,
                   CurvedCoarseCells<3> *);
  template std::unique_ptr<const dealii::Mapping<2>>
  make_curved_mapping<2>(dealii::Triangulation<2> &,
                         const CurvedCoarseCells<2> &,
                         unsigned int);
  template std::unique_ptr<const dealii::Mapping<3>>
  make_curved_mapping<3>(dealii::Triangulation<3> &,
                         const CurvedCoarseCells<3> &,
                         unsigned int);
} // namespace vbe
