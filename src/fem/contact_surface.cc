#include <vbe/fem/connected_bodies.h>
#include <vbe/fem/contact_surface.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    using dealii::types::global_dof_index;

    // Lattice coordinates of the support points of a face of degree k:
    // each coordinate's rank among the distinct values it takes (the
    // points need not be equispaced).
    template <int dim>
    std::vector<std::array<unsigned int, dim - 1>>
    lattice_of(const std::vector<dealii::Point<dim - 1>> &points)
    {
      std::vector<std::array<unsigned int, dim - 1>> lattice(points.size());
      for (unsigned int d = 0; d < dim - 1; ++d)
        {
          std::vector<double> values;
          for (const auto &p : points)
            values.push_back(p[d]);
          std::sort(values.begin(), values.end());
          values.erase(std::unique(values.begin(), values.end(),
                                   [](const double a, const double b) {
                                     return std::abs(a - b) < 1e-10;
                                   }),
                       values.end());
          for (std::size_t i = 0; i < points.size(); ++i)
            lattice[i][d] = static_cast<unsigned int>(
              std::lower_bound(values.begin(), values.end(),
                               points[i][d] - 1e-10) -
              values.begin());
        }
      return lattice;
    }

    // The linear primitives of one face, as indices into its nodes.
    template <int dim>
    std::vector<std::array<unsigned int, dim>>
    split_face(const std::vector<std::array<unsigned int, dim - 1>> &lattice,
               const unsigned int                                    k,
               const bool                                            simplex)
    {
      std::map<std::array<unsigned int, dim - 1>, unsigned int> node_at;
      for (unsigned int i = 0; i < lattice.size(); ++i)
        node_at[lattice[i]] = i;
      std::vector<std::array<unsigned int, dim>> pieces;
      if constexpr (dim == 2)
        {
          for (unsigned int i = 0; i < k; ++i)
            pieces.push_back({node_at.at({i}), node_at.at({i + 1})});
        }
      else
        {
          const auto n = [&](const unsigned int i, const unsigned int j) {
            return node_at.at({i, j});
          };
          for (unsigned int i = 0; i < k; ++i)
            for (unsigned int j = 0; j < k; ++j)
              if (!simplex)
                {
                  pieces.push_back({n(i, j), n(i + 1, j), n(i + 1, j + 1)});
                  pieces.push_back({n(i, j), n(i + 1, j + 1), n(i, j + 1)});
                }
              else if (i + j < k)
                {
                  pieces.push_back({n(i, j), n(i + 1, j), n(i, j + 1)});
                  if (i + j + 1 < k)
                    pieces.push_back(
                      {n(i + 1, j), n(i + 1, j + 1), n(i, j + 1)});
                }
        }
      return pieces;
    }

    // This rank's primitives, flat: per primitive and vertex its dim dofs
    // (into dofs) and its dim reference coordinates (into coordinates).
    template <int dim>
    void
    local_primitives(const Discretization<dim>                     &disc,
                     const std::vector<dealii::types::boundary_id> &ids,
                     std::vector<global_dof_index>                 &dofs,
                     std::vector<double>                           &coordinates)
    {
      const auto &fe   = disc.fe;
      const auto &base = fe.base_element(0);
      std::map<global_dof_index, dealii::Point<dim>> support;
      dealii::DoFTools::map_dofs_to_support_points(disc.mapping,
                                                   disc.dof_handler, support);
      std::vector<global_dof_index> face_dofs;
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        {
          if (!cell->is_locally_owned() || !cell->at_boundary())
            continue;
          for (const unsigned int f : cell->face_indices())
            {
              const auto face = cell->face(f);
              if (!face->at_boundary() ||
                  (!ids.empty() && std::find(ids.begin(), ids.end(),
                                             face->boundary_id()) == ids.end()))
                continue;
              face_dofs.resize(fe.n_dofs_per_face(f));
              face->get_dof_indices(face_dofs);
              std::vector<std::array<global_dof_index, dim>> node_dofs(
                base.n_dofs_per_face(f));
              for (unsigned int i = 0; i < face_dofs.size(); ++i)
                {
                  const auto [c, b] = fe.face_system_to_component_index(i, f);
                  node_dofs[b][c]   = face_dofs[i];
                }
              const auto lattice =
                lattice_of<dim>(base.get_unit_face_support_points(f));
              for (const auto &piece :
                   split_face<dim>(lattice, fe.degree, disc.is_simplex()))
                for (const unsigned int node : piece)
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      dofs.push_back(node_dofs[node][d]);
                      coordinates.push_back(support.at(node_dofs[node][0])[d]);
                    }
            }
        }
    }

    // Connected components of the surface graph (union-find on faces).
    template <int dim>
    void
    find_components(ContactSurface<dim> &surface)
    {
      std::vector<unsigned int> parent(surface.vertices.size());
      std::iota(parent.begin(), parent.end(), 0u);
      const auto root = [&](unsigned int v) {
        while (parent[v] != v)
          v = parent[v] = parent[parent[v]];
        return v;
      };
      for (const auto &face : surface.faces)
        for (unsigned int i = 1; i < dim; ++i)
          parent[root(face[i])] = root(face[0]);
      std::map<unsigned int, unsigned int> number;
      surface.component.resize(surface.vertices.size());
      for (unsigned int v = 0; v < surface.vertices.size(); ++v)
        {
          const auto [it, added] =
            number.emplace(root(v), static_cast<unsigned int>(number.size()));
          surface.component[v] = it->second;
        }
      surface.n_components = number.size();
    }

    // The body of each vertex: set by the rank owning its first dof (each
    // dof has one owner), summed over the ranks.
    template <int dim>
    void
    find_bodies(const Discretization<dim> &disc, ContactSurface<dim> &surface)
    {
      const ConnectedBodies<dim> bodies = find_connected_bodies(disc.dof_handler);
      std::vector<unsigned int>  body(surface.vertices.size(), 0);
      for (std::size_t v = 0; v < body.size(); ++v)
        if (bodies.owned_dofs.is_element(surface.vertices[v].dofs[0]))
          body[v] = bodies.body_of(surface.vertices[v].dofs[0]);
      dealii::Utilities::MPI::sum(body, disc.communicator(), body);
      surface.body     = std::move(body);
      surface.n_bodies = bodies.n_bodies;
    }
  } // namespace

  template <int dim>
  ContactSurface<dim>
  extract_contact_surface(
    const Discretization<dim>                     &disc,
    const std::vector<dealii::types::boundary_id> &boundary_ids)
  {
    if (disc.fe.degree > 2)
      throw std::invalid_argument(
        "the contact surface is made for elements of degree 1 and 2 (the "
        "mesh has degree " + std::to_string(disc.fe.degree) + ")");
    std::vector<global_dof_index> local_dofs;
    std::vector<double>           local_coordinates;
    local_primitives(disc, boundary_ids, local_dofs, local_coordinates);
    const MPI_Comm comm = disc.communicator();
    const auto     all_dofs = dealii::Utilities::MPI::all_gather(comm, local_dofs);
    const auto     all_coordinates =
      dealii::Utilities::MPI::all_gather(comm, local_coordinates);

    // Vertices by their first dof, so that their order is the same on
    // every rank and for every partition of the cells.
    ContactSurface<dim>                          surface;
    std::map<global_dof_index, typename ContactSurface<dim>::Vertex> by_dof;
    for (std::size_t r = 0; r < all_dofs.size(); ++r)
      for (std::size_t i = 0; i < all_dofs[r].size(); i += dim)
        {
          typename ContactSurface<dim>::Vertex v;
          for (unsigned int d = 0; d < dim; ++d)
            {
              v.dofs[d] = all_dofs[r][i + d];
              v.X[d]    = all_coordinates[r][i + d];
            }
          by_dof.emplace(v.dofs[0], v);
        }
    std::map<global_dof_index, unsigned int> index_of;
    for (const auto &[dof, v] : by_dof)
      {
        index_of[dof] = static_cast<unsigned int>(surface.vertices.size());
        surface.vertices.push_back(v);
      }
    for (std::size_t r = 0; r < all_dofs.size(); ++r)
      for (std::size_t i = 0; i < all_dofs[r].size(); i += dim * dim)
        {
          std::array<unsigned int, dim> face;
          for (unsigned int k = 0; k < dim; ++k)
            face[k] = index_of.at(all_dofs[r][i + k * dim]);
          surface.faces.push_back(face);
        }
    std::sort(surface.faces.begin(), surface.faces.end());

    for (const auto &face : surface.faces)
      for (unsigned int a = 0; a < dim; ++a)
        {
          const unsigned int b = (a + 1) % dim;
          if (dim == 2 && a == 1)
            break; // a segment is one edge
          surface.edges.push_back(
            {std::min(face[a], face[b]), std::max(face[a], face[b])});
        }
    std::sort(surface.edges.begin(), surface.edges.end());
    surface.edges.erase(std::unique(surface.edges.begin(), surface.edges.end()),
                        surface.edges.end());
    find_components(surface);
    find_bodies(disc, surface);
    return surface;
  }

  template struct ContactSurface<2>;
  template struct ContactSurface<3>;
  template ContactSurface<2>
  extract_contact_surface(const Discretization<2> &,
                          const std::vector<dealii::types::boundary_id> &);
  template ContactSurface<3>
  extract_contact_surface(const Discretization<3> &,
                          const std::vector<dealii::types::boundary_id> &);
} // namespace vbe
