#include <vbe/fem/discretization.h>
#include <vbe/fem/memory_estimate.h>
#include <vbe/fem/rigid_body_modes.h>
#include <vbe/fem/mesh_factory.h>
#include <vbe/fem/mesh_manifolds.h>

#include <vbe/base/input_error.h>

#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/fe_simplex_p.h>
#include <deal.II/fe/mapping_fe.h>
#include <deal.II/fe/mapping_fe_field.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_index_access.h>

#include <Epetra_CrsGraph.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <limits>
#include <map>

namespace vbe
{
  namespace
  {
    template <int dim>
    std::string
    variables(const bool with_time)
    {
      std::string v = dim == 2 ? "x,y" : "x,y,z";
      return with_time ? v + ",t" : v;
    }

    // What deal.II 9.4 offers on simplices, checked before it is used.
    void
    check_simplex_settings(const DiscretizationSettings &settings)
    {
      const auto &d = settings.discretization;
      if (d.fe_degree > 2)
        throw InputError(settings.file,
                         "Discretization/Finite element degree",
                         "is " + std::to_string(d.fe_degree) +
                           ", but the mesh has triangles/tetrahedra, whose "
                           "FE_SimplexP elements have degree 1 or 2");
      if (d.quadrature_points > 4)
        throw InputError(settings.file,
                         "Discretization/Quadrature points",
                         "is " + std::to_string(d.quadrature_points) +
                           ", but simplex Gauss rules (QGaussSimplex) go up "
                           "to 4 points per direction");
      // Row sums of the P2 mass vanish at the vertices of a tetrahedron
      // (and on triangles they are zero at the vertices): no positive
      // diagonal mass to lump to.
      if (d.lumped_mass && d.fe_degree >= 2)
        throw InputError(settings.file,
                         "Discretization/Lumped mass",
                         "row-sum lumping of P2 on triangles/tetrahedra gives "
                         "zero or negative vertex masses; use the consistent "
                         "mass (Lumped mass = false) or degree 1");
    }

    // Refuses, before refining, a settings that would not fit (collective).
    void
    check_memory(const DiscretizationSettings &settings,
                 const double       coarse_cells,
                 const double       coarse_boundary_faces,
                 const bool         simplex,
                 MPI_Comm           comm)
    {
      const MemoryEstimate need =
        estimate_memory(settings,
                        coarse_cells,
                        coarse_boundary_faces,
                        simplex,
                        dealii::Utilities::MPI::n_mpi_processes(comm));
      const double limit = memory_limit_bytes(settings, comm);
      if (need.bytes <= limit)
        return;
      std::ostringstream why;
      why << std::setprecision(3) << "the refined scene needs about "
          << need.bytes / 1073741824.0 << " GiB per rank (" << need.cells
          << " cells, " << need.dofs << " dofs), more than the "
          << limit / 1073741824.0 << " GiB "
          << (settings.discretization.memory_limit_gib > 0 ?
                "of Discretization/Memory limit" :
                "available per rank on this machine")
          << "; use fewer refinements, or set Discretization/Memory limit";
      throw InputError(settings.file, "Mesh/Global refinements", why.str());
    }

    // The refined mesh, distributed: hypercubes on p4est; simplices
    // refined serially, flattened to one level and partitioned by METIS
    // into a fully distributed mesh (the same on every rank: each rank
    // reads the coarse mesh and makes the same deterministic choices).
    template <int dim>
    std::unique_ptr<dealii::parallel::DistributedTriangulationBase<dim>>
    make_triangulation(const DiscretizationSettings &settings,
                       MPI_Comm                      comm,
                       bool                         &simplex,
                       CurvedCoarseCells<dim>       &curved)
    {
      dealii::Triangulation<dim> coarse;
      create_coarse_mesh(settings, coarse, comm, &curved); // comm: gmsh on one rank
      simplex = !coarse.all_reference_cells_are_hyper_cube();
      if (simplex)
        check_simplex_settings(settings);
      unsigned int boundary_faces = 0;
      for (const auto &cell : coarse.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          boundary_faces += face->at_boundary() ? 1 : 0;
      check_memory(settings, coarse.n_active_cells(), boundary_faces, simplex,
                   comm);
      if (!simplex)
        {
          auto t =
            std::make_unique<dealii::parallel::distributed::Triangulation<dim>>(
              comm);
          t->copy_triangulation(coarse);
          bind_manifolds_to(*t); // coarse is gone after this
          t->refine_global(settings.mesh.global_refinements);
          return t;
        }
      coarse.refine_global(settings.mesh.global_refinements);
      if (curved.degree > 0 && settings.discretization.curved_geometry)
        curve_refined_simplices(coarse, curved); // before it forgets parents
      dealii::Triangulation<dim> flat;
      dealii::GridGenerator::flatten_triangulation(coarse, flat);
      dealii::GridTools::partition_triangulation(
        dealii::Utilities::MPI::n_mpi_processes(comm), flat);
      auto t =
        std::make_unique<dealii::parallel::fullydistributed::Triangulation<dim>>(
          comm);
      t->create_triangulation(
        dealii::TriangulationDescription::Utilities::
          create_description_from_triangulation(flat, comm));
      return t;
    }

    template <int dim>
    std::unique_ptr<const dealii::FESystem<dim>>
    make_fe(const bool simplex, const unsigned int degree)
    {
      if (simplex)
        return std::make_unique<dealii::FESystem<dim>>(
          dealii::FE_SimplexP<dim>(degree), dim);
      return std::make_unique<dealii::FESystem<dim>>(dealii::FE_Q<dim>(degree),
                                                     dim);
    }

    // Straight-sided cells, unless the hypercube mesh has curved manifolds
    // and the scene wants them followed: then MappingQ(p), its support
    // points computed once (the transfinite manifold of a ball's interior
    // costs a Newton solve per point, too much for every cell pass).
    template <int dim>
    std::unique_ptr<const dealii::Mapping<dim>>
    make_mapping(const bool                    simplex,
                 const DiscretizationParameters &parameters,
                 const CurvedCoarseCells<dim>  &curved,
                 dealii::Triangulation<dim>    &triangulation)
    {
      if (simplex && parameters.curved_geometry && curved.degree > 0 &&
          parameters.fe_degree > 1)
        return make_curved_simplex_mapping(triangulation, curved,
                                           triangulation.get_communicator());
      if (simplex)
        return std::make_unique<dealii::MappingFE<dim>>(
          dealii::FE_SimplexP<dim>(1));
      if (parameters.curved_geometry && curved.degree > 0)
        return make_curved_mapping(triangulation, curved,
                                   std::min(curved.degree,
                                            parameters.fe_degree));
      if (parameters.curved_geometry && parameters.fe_degree > 1 &&
          has_curved_manifolds(triangulation))
        {
          auto cached =
            std::make_unique<dealii::MappingQCache<dim>>(parameters.fe_degree);
          cached->initialize(dealii::MappingQ<dim>(parameters.fe_degree),
                             triangulation);
          return cached;
        }
      return std::make_unique<dealii::MappingQ1<dim>>();
    }

    // n points per direction (QGauss) or the simplex rule of the same
    // polynomial exactness 2n - 1 (QGaussSimplex, n <= 4 in deal.II 9.4).
    template <int dim>
    dealii::Quadrature<dim>
    make_quadrature(const bool simplex, const unsigned int n)
    {
      if (simplex)
        return dealii::QGaussSimplex<dim>(n);
      return dealii::QGauss<dim>(n);
    }

    unsigned int
    quadrature_points(const DiscretizationSettings &settings)
    {
      return settings.discretization.quadrature_points > 0 ?
               settings.discretization.quadrature_points :
               settings.discretization.fe_degree + 1;
    }

    // Diagonal of the bounding box of the whole reference mesh (a fully
    // distributed mesh knows only its own and its ghost cells).
    template <int dim>
    double
    global_box_diagonal(const dealii::Triangulation<dim> &tria, MPI_Comm comm)
    {
      dealii::Point<dim> lower, upper;
      for (unsigned int d = 0; d < dim; ++d)
        {
          lower[d] = std::numeric_limits<double>::max();
          upper[d] = -std::numeric_limits<double>::max();
        }
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int d = 0; d < dim; ++d)
              {
                lower[d] = std::min(lower[d], cell->vertex(v)[d]);
                upper[d] = std::max(upper[d], cell->vertex(v)[d]);
              }
      for (unsigned int d = 0; d < dim; ++d)
        {
          lower[d] = dealii::Utilities::MPI::min(lower[d], comm);
          upper[d] = dealii::Utilities::MPI::max(upper[d], comm);
        }
      return lower.distance(upper);
    }
  } // namespace

  template <int dim>
  Discretization<dim>::Discretization(
    const DiscretizationSettings &settings_,
    MPI_Comm                      communicator)
    : triangulation_storage(
        make_triangulation<dim>(settings_, communicator, simplex, curved_cells))
    , fe_storage(make_fe<dim>(simplex, settings_.discretization.fe_degree))
    , mapping_storage(make_mapping<dim>(simplex,
                                        settings_.discretization,
                                        curved_cells,
                                        *triangulation_storage))
    , triangulation(*triangulation_storage)
    , fe(*fe_storage)
    , quadrature(make_quadrature<dim>(simplex, quadrature_points(settings_)))
    , face_quadrature(
        make_quadrature<dim - 1>(simplex, quadrature_points(settings_)))
    , mapping(*mapping_storage)
    , dof_handler(triangulation)
    , mpi_communicator(communicator)
    , boundary(settings_.boundary)
  {
    size_of_body = global_box_diagonal(triangulation, communicator);
    if (const auto *curved =
          dynamic_cast<const dealii::MappingQ<dim> *>(&mapping))
      degree_of_mapping = curved->get_degree();
    else if (dynamic_cast<const dealii::MappingFEField<
               dim, dim, dealii::TrilinosWrappers::MPI::Vector> *>(&mapping))
      degree_of_mapping = 2; // curved simplices

    dof_handler.distribute_dofs(fe);
    owned_dofs = dof_handler.locally_owned_dofs();
    dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);
    owned_layout.reinit(owned_dofs, mpi_communicator);
    ghosted_layout.reinit(owned_dofs, relevant_dofs, mpi_communicator);

    dof_component.resize(fe.n_dofs_per_cell());
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      dof_component[i] = fe.system_to_component_index(i).first;

    homogeneous_constraints.reinit(relevant_dofs);
    dealii::DoFTools::make_hanging_node_constraints(dof_handler,
                                                    homogeneous_constraints);
    const dealii::Functions::ZeroFunction<dim> zero(dim);
    for (const auto id : boundary.clamped_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, homogeneous_constraints);
    for (const auto id : boundary.prescribed_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, homogeneous_constraints);
    homogeneous_constraints.close();
  }

  template <int dim>
  const dealii::TrilinosWrappers::SparsityPattern &
  Discretization<dim>::cells_pattern() const
  {
    if (!sparsity)
      {
        auto pattern =
          std::make_unique<dealii::TrilinosWrappers::SparsityPattern>();
        make_pattern({}, *pattern);
        sparsity = std::move(pattern);
      }
    return *sparsity;
  }

  template <int dim>
  std::shared_ptr<const dealii::MatrixFree<dim, double>>
  Discretization<dim>::matrix_free() const
  {
    if (!shared_matrix_free)
      {
        AssertThrow(!simplex && quadrature.is_tensor_product(),
                    dealii::ExcMessage("MatrixFree needs hexahedra"));
        typename dealii::MatrixFree<dim, double>::AdditionalData data;
        data.mapping_update_flags = dealii::update_values |
                                    dealii::update_gradients |
                                    dealii::update_JxW_values;
        auto made = std::make_shared<dealii::MatrixFree<dim, double>>();
        made->reinit(mapping, dof_handler, homogeneous_constraints,
                     quadrature.get_tensor_basis()[0], data);
        shared_matrix_free = made;
      }
    return shared_matrix_free;
  }

  // The cells' couplings and @p extra (owned rows) into @p pattern, from
  // the cells (reinit_matrix(m, extra) reads the kept pattern's Epetra
  // graph instead: deal.II's row iterator over a distributed Trilinos
  // pattern costs O(n) per row, the graph's local rows do not).
  template <int dim>
  void
  Discretization<dim>::make_pattern(
    const std::vector<std::pair<dealii::types::global_dof_index,
                                dealii::types::global_dof_index>> &extra,
    dealii::TrilinosWrappers::SparsityPattern &pattern) const
  {
    dealii::DynamicSparsityPattern dsp(relevant_dofs);
    dealii::DoFTools::make_sparsity_pattern(dof_handler, dsp,
                                            homogeneous_constraints, false);
    for (const auto &[row, column] : extra)
      {
        Assert(owned_dofs.is_element(row), dealii::ExcInternalError());
        dsp.add(row, column);
      }
    dealii::SparsityTools::distribute_sparsity_pattern(dsp, owned_dofs,
                                                       mpi_communicator,
                                                       relevant_dofs);
    pattern.reinit(owned_dofs, owned_dofs, dsp, mpi_communicator);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_vector(VectorType &v) const
  {
    v.reinit(owned_layout);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_ghosted_vector(VectorType &v) const
  {
    v.reinit(ghosted_layout);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_matrix(MatrixType &m) const
  {
    m.reinit(cells_pattern());
  }

  template <int dim>
  void
  Discretization<dim>::reinit_matrix(
    MatrixType &m,
    const std::vector<std::pair<dealii::types::global_dof_index,
                                dealii::types::global_dof_index>> &extra) const
  {
    // The kept cells' pattern's owned rows (the distributed pattern they
    // were made from had the same owned rows) merged with @p extra's: the
    // same entries as make_pattern(extra, ...) gives without going over
    // the cells again, and the same Trilinos construction from them.
    using Coupling = std::pair<dealii::types::global_dof_index,
                               dealii::types::global_dof_index>;
    std::vector<Coupling> sorted_copy;
    const bool            sorted  = std::is_sorted(extra.begin(), extra.end());
    if (!sorted)
      {
        sorted_copy = extra;
        std::sort(sorted_copy.begin(), sorted_copy.end());
      }
    const auto &entries = sorted ? extra : sorted_copy;
    auto        next    = entries.begin();
    const Epetra_CrsGraph &cells   = cells_pattern().trilinos_sparsity_pattern();
    const auto            &columns = cells.ColMap();
    dealii::DynamicSparsityPattern dsp(relevant_dofs);
    std::vector<dealii::types::global_dof_index> row_columns, extra_columns,
      merged;
    for (int local_row = 0; local_row < cells.NumMyRows(); ++local_row)
      {
        const dealii::types::global_dof_index row =
          dealii::TrilinosWrappers::global_index(cells.RowMap(), local_row);
        int  n       = 0;
        int *indices = nullptr;
        cells.ExtractMyRowView(local_row, n, indices);
        row_columns.resize(n);
        for (int k = 0; k < n; ++k)
          row_columns[k] =
            dealii::TrilinosWrappers::global_index(columns, indices[k]);
        std::sort(row_columns.begin(), row_columns.end());
        for (; next != entries.end() && next->first < row; ++next)
          Assert(owned_dofs.is_element(next->first),
                 dealii::ExcInternalError());
        extra_columns.clear();
        for (; next != entries.end() && next->first == row; ++next)
          extra_columns.push_back(next->second);
        const std::vector<dealii::types::global_dof_index> *all = &row_columns;
        if (!extra_columns.empty())
          {
            merged.clear();
            std::set_union(row_columns.begin(), row_columns.end(),
                           extra_columns.begin(), extra_columns.end(),
                           std::back_inserter(merged));
            merged.erase(std::unique(merged.begin(), merged.end()),
                         merged.end());
            all = &merged;
          }
        dsp.add_entries(row, all->begin(), all->end(), true);
      }
    Assert(next == entries.end(), dealii::ExcInternalError());
    dealii::TrilinosWrappers::SparsityPattern pattern;
    pattern.reinit(owned_dofs, owned_dofs, dsp, mpi_communicator);
    m.reinit(pattern);
  }

  template <int dim>
  void
  Discretization<dim>::apply_boundary_values(const double time,
                                             VectorType  &u) const
  {
    std::map<dealii::types::global_dof_index, double> values;
    const dealii::Functions::ZeroFunction<dim>        zero(dim);
    for (const auto id : boundary.clamped_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, values);
    if (!boundary.prescribed_ids.empty())
      {
        dealii::FunctionParser<dim> motion(dim);
        motion.initialize(variables<dim>(true),
                          boundary.prescribed_displacement,
                          {{"pi", M_PI}},
                          true);
        motion.set_time(time);
        for (const auto id : boundary.prescribed_ids)
          dealii::VectorTools::interpolate_boundary_values(
            mapping, dof_handler, id, motion, values);
      }
    for (const auto &[dof, value] : values)
      if (owned_dofs.is_element(dof))
        u[dof] = value;
    u.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  void
  Discretization<dim>::interpolate(const std::string &expressions,
                                   VectorType        &u) const
  {
    dealii::FunctionParser<dim> f(dim);
    f.initialize(variables<dim>(false), expressions, {{"pi", M_PI}});
    dealii::VectorTools::interpolate(mapping, dof_handler, f, u);
  }

  template <int dim>
  double
  Discretization<dim>::reference_volume() const
  {
    dealii::FEValues<dim> fe_values(mapping, fe, quadrature,
                                    dealii::update_JxW_values);
    double                volume = 0.0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          for (const unsigned int q : fe_values.quadrature_point_indices())
            volume += fe_values.JxW(q);
        }
    return dealii::Utilities::MPI::sum(volume, mpi_communicator);
  }

  template <int dim>
  std::vector<VectorType>
  Discretization<dim>::rigid_body_modes() const
  {
    return make_rigid_body_modes(mapping, dof_handler);
  }

  template class Discretization<2>;
  template class Discretization<3>;
} // namespace vbe
