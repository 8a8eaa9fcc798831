#include <vbe/fem/coarse_cell_maps.h>
#include <vbe/fem/curved_coarse_cells.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_fe_field.h>
#include <deal.II/lac/trilinos_vector.h>

#include <algorithm>

// Curved triangles/tetrahedra of a second-order gmsh mesh: curved while
// the mesh is serial and remembers its coarse cells, then carried into the
// fully distributed mesh by vertex and edge-midpoint positions.

namespace vbe
{
  namespace
  {
    template <int dim>
    std::array<double, 2 * dim>
    edge_key(const dealii::Point<dim> &a, const dealii::Point<dim> &b)
    {
      std::array<double, dim> p, q;
      for (unsigned int d = 0; d < dim; ++d)
        {
          p[d] = a[d];
          q[d] = b[d];
        }
      if (q < p)
        std::swap(p, q);
      std::array<double, 2 * dim> key;
      std::copy(p.begin(), p.end(), key.begin());
      std::copy(q.begin(), q.end(), key.begin() + dim);
      return key;
    }

    // The cell's own numbers of the two vertices of its line @p l.
    template <typename Cell>
    std::array<unsigned int, 2>
    line_ends(const Cell &cell, const unsigned int l)
    {
      std::array<unsigned int, 2> ends{{0, 0}};
      for (unsigned int e = 0; e < 2; ++e)
        for (const unsigned int v : cell->vertex_indices())
          if (cell->vertex_index(v) == cell->line(l)->vertex_index(e))
            ends[e] = v;
      return ends;
    }

    // The straight (affine) cell's unit coordinates of x.
    template <int dim, typename Cell>
    dealii::Point<dim>
    unit_point(const Cell &cell, const dealii::Point<dim> &x)
    {
      dealii::Tensor<2, dim> jacobian;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int d = 0; d < dim; ++d)
          jacobian[d][i] = cell->vertex(i + 1)[d] - cell->vertex(0)[d];
      return dealii::Point<dim>(dealii::invert(jacobian) * (x - cell->vertex(0)));
    }

    // Each position dof of a FE_SimplexP(2)^dim cell: its vertex's or its
    // edge's curved midpoint's component.
    template <int dim, typename Cell>
    double
    position_value(const Cell                   &cell,
                   const dealii::FESystem<dim>  &fe,
                   const unsigned int            i,
                   const CurvedCoarseCells<dim> &curved)
    {
      const auto [component, base] = fe.system_to_component_index(i);
      const auto reference = cell->reference_cell();
      if (base < reference.n_vertices())
        return cell->vertex(base)[component];
      const auto unit = fe.base_element(0).get_unit_support_points()[base];
      for (const unsigned int l : reference.line_indices())
        {
          const auto [a, b] = line_ends(cell, l);
          const auto mid = 0.5 * (reference.template vertex<dim>(a) +
                                  reference.template vertex<dim>(b));
          if (mid.distance(unit) < 1e-12)
            return curved.edge_midpoints
              .at(edge_key(cell->vertex(a), cell->vertex(b)))[component];
        }
      throw std::runtime_error("P2 support point not on an edge");
    }

    // FE_SimplexP(2) positions, owned with their DoFHandler ahead of the
    // MappingFEField that reads them (base classes are built in order).
    template <int dim>
    struct PositionField
    {
      PositionField(const dealii::Triangulation<dim> &triangulation,
                    const CurvedCoarseCells<dim>     &curved,
                    MPI_Comm                          comm)
        : fe(dealii::FE_SimplexP<dim>(2), dim)
        , dofs(triangulation)
      {
        dofs.distribute_dofs(fe);
        const dealii::IndexSet owned = dofs.locally_owned_dofs();
        dealii::IndexSet       relevant;
        dealii::DoFTools::extract_locally_relevant_dofs(dofs, relevant);
        dealii::TrilinosWrappers::MPI::Vector values(owned, comm);
        std::vector<dealii::types::global_dof_index> indices(
          fe.n_dofs_per_cell());
        for (const auto &cell : dofs.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_indices(indices);
              for (unsigned int i = 0; i < indices.size(); ++i)
                if (owned.is_element(indices[i]))
                  values[indices[i]] = position_value(cell, fe, i, curved);
            }
        values.compress(dealii::VectorOperation::insert);
        positions.reinit(owned, relevant, comm);
        positions = values;
      }

      dealii::FESystem<dim>                 fe;
      dealii::DoFHandler<dim>               dofs;
      dealii::TrilinosWrappers::MPI::Vector positions;
    };

    template <int dim>
    class CurvedSimplexMapping
      : private PositionField<dim>,
        public dealii::MappingFEField<dim, dim,
                                      dealii::TrilinosWrappers::MPI::Vector>
    {
    public:
      CurvedSimplexMapping(const dealii::Triangulation<dim> &triangulation,
                           const CurvedCoarseCells<dim>     &curved,
                           MPI_Comm                          comm)
        : PositionField<dim>(triangulation, curved, comm)
        , dealii::MappingFEField<dim, dim,
                                 dealii::TrilinosWrappers::MPI::Vector>(
            this->dofs, this->positions)
      {}
    };
  } // namespace

  template <int dim>
  void
  curve_refined_simplices(dealii::Triangulation<dim> &triangulation,
                          CurvedCoarseCells<dim>     &curved)
  {
    const dealii::FE_SimplexP<dim> fe(2);
    const auto curved_point = [&](const auto &cell, const dealii::Point<dim> &xi) {
      const auto         coarse   = coarse_ancestor(cell);
      dealii::Point<dim> straight = cell->vertex(0);
      for (unsigned int i = 0; i < dim; ++i)
        straight += xi[i] * (cell->vertex(i + 1) - cell->vertex(0));
      return coarse_map_point(curved, fe, coarse,
                              unit_point<dim>(coarse, straight));
    };
    std::map<unsigned int, dealii::Point<dim>> moved;
    std::vector<std::pair<std::array<unsigned int, 2>, dealii::Point<dim>>>
      midpoints;
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const auto reference = cell->reference_cell();
        for (const unsigned int v : cell->vertex_indices())
          moved[cell->vertex_index(v)] =
            curved_point(cell, reference.template vertex<dim>(v));
        for (const unsigned int l : reference.line_indices())
          {
            const auto [a, b] = line_ends(cell, l);
            midpoints.push_back(
              {{{cell->vertex_index(a), cell->vertex_index(b)}},
               curved_point(cell, 0.5 * (reference.template vertex<dim>(a) +
                                         reference.template vertex<dim>(b)))});
          }
      }
    for (const auto &[ends, x] : midpoints)
      curved.edge_midpoints[edge_key(moved.at(ends[0]), moved.at(ends[1]))] =
        x;
    move_vertices(triangulation, moved);
  }

  template <int dim>
  std::unique_ptr<const dealii::Mapping<dim>>
  make_curved_simplex_mapping(const dealii::Triangulation<dim> &triangulation,
                              const CurvedCoarseCells<dim>     &curved,
                              MPI_Comm                          comm)
  {
    return std::make_unique<CurvedSimplexMapping<dim>>(triangulation, curved,
                                                       comm);
  }

  template void
  curve_refined_simplices<2>(dealii::Triangulation<2> &, CurvedCoarseCells<2> &);
  template void
  curve_refined_simplices<3>(dealii::Triangulation<3> &, CurvedCoarseCells<3> &);
  template std::unique_ptr<const dealii::Mapping<2>>
  make_curved_simplex_mapping<2>(const dealii::Triangulation<2> &,
                                 const CurvedCoarseCells<2> &, MPI_Comm);
  template std::unique_ptr<const dealii::Mapping<3>>
  make_curved_simplex_mapping<3>(const dealii::Triangulation<3> &,
                                 const CurvedCoarseCells<3> &, MPI_Comm);
} // namespace vbe
