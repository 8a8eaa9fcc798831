#include <vbe/energy/elastic_term.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/level_constraints.h>
#include <vbe/energy/matrix_free_energy.h>
#include <vbe/energy/matrix_free_loops.h>
#include <vbe/energy/matrix_free_hessian.h>
#include <vbe/fem/rigid_body_modes.h>
#include <vbe/energy/tangent_cache.h>

#include <deal.II/base/parallel.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/tools.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <array>
#include <stdexcept>
#include <type_traits>

namespace vbe
{
  using dealii::VectorizedArray;
  using VA = VectorizedArray<double>;
  using tangent_cache::apply_point_tangent;
  using tangent_cache::cache_point_tangent;
  using tangent_cache::expand_point_tangent;

  template <int dim>
  std::string
  MatrixFreeHessian<dim>::unsupported_reason(
    const IncrementalPotential<dim> &potential,
    const HessianProjection          projection)
  {
    if (projection == HessianProjection::element)
      return "'Hessian projection = element' needs the cell matrices";
    // The terms, cells and quadrature: the rule of the potential's own
    // matrix-free evaluation, which runs beside this operator.
    return matrix_free_refusal(potential);
  }

  namespace
  {
    /** The degrees of the levels, coarsest first: p, p/2, ..., 1 reversed. */
    std::vector<unsigned int>
    halved_degrees(unsigned int p)
    {
      std::vector<unsigned int> degrees{p};
      while (p > 1)
        degrees.insert(degrees.begin(), p /= 2);
      return degrees;
    }

    /** FE_Q(@p degree)^dim on @p mesh, its dofs, and its constraints:
     * hanging nodes and what @p clamp(dofs, constraints) adds. */
    template <int dim, typename Clamp>
    void
    make_level(const dealii::Triangulation<dim>          &mesh,
               const unsigned int                         degree,
               std::unique_ptr<dealii::FESystem<dim>>    &fe,
               std::unique_ptr<dealii::DoFHandler<dim>>  &dofs,
               dealii::AffineConstraints<double>         &constraints,
               const Clamp                               &clamp)
    {
      fe = std::make_unique<dealii::FESystem<dim>>(dealii::FE_Q<dim>(degree),
                                                   dim);
      dofs = std::make_unique<dealii::DoFHandler<dim>>(mesh);
      dofs->distribute_dofs(*fe);
      constraints.reinit(dealii::DoFTools::extract_locally_relevant_dofs(*dofs));
      dealii::DoFTools::make_hanging_node_constraints(*dofs, constraints);
      clamp(*dofs, constraints);
      constraints.close();
    }
  } // namespace

  template <int dim>
  struct MatrixFreeHessian<dim>::PointData
  {
    const VA    *tangent; // n_q_points x entries
    unsigned int entries; // per point
    bool         compact; // CompactTangent's G, a, b, c, or the upper triangle
    VA           density; // per cell
    double       mass_coefficient;
  };

  namespace
  {
    /**
     * The quadrature-point work of H v on an evaluated FEEvaluation:
     * A : grad v from the cached upper triangle, and the mass.
     */
    template <int dim, typename Evaluator, typename Data>
    void
    submit_hessian_action(Evaluator &phi, const Data &data)
    {
      constexpr unsigned int n = dim * dim;
      const bool mass = data.mass_coefficient != 0.0;
      for (const unsigned int q : phi.quadrature_point_indices())
        {
          const auto grad = phi.get_gradient(q);
          VA         g[n], o[n];
          for (unsigned int c = 0; c < dim; ++c)
            for (unsigned int J = 0; J < dim; ++J)
              g[c * dim + J] = grad[c][J];
          apply_point_tangent<dim>(data.tangent + q * data.entries, data.compact,
                                   g, o);
          dealii::Tensor<1, dim, dealii::Tensor<1, dim, VA>> flux;
          for (unsigned int c = 0; c < dim; ++c)
            for (unsigned int J = 0; J < dim; ++J)
              flux[c][J] = o[c * dim + J];
          phi.submit_gradient(flux, q);
          if (mass)
            phi.submit_value(phi.get_value(q) *
                               (data.mass_coefficient * data.density),
                             q);
        }
    }

    /** H v on one cell batch whose dof values @p phi holds: the same cell
     * operation for the product, its diagonal and the Q1 matrix. */
    template <int dim, typename Evaluator, typename Data>
    void
    integrate_hessian_action(Evaluator &phi, const Data &data)
    {
      const auto flags = data.mass_coefficient != 0.0 ?
                           dealii::EvaluationFlags::values |
                             dealii::EvaluationFlags::gradients :
                           dealii::EvaluationFlags::gradients;
      phi.evaluate(flags);
      submit_hessian_action<dim>(phi, data);
      phi.integrate(flags);
    }
  } // namespace

  template <int dim>
  MatrixFreeHessian<dim>::MatrixFreeHessian(
    const IncrementalPotential<dim> &potential,
    const bool                       own_degree_only)
    : disc(potential.discretization())
    , mapping(&disc.mapping)
  {
    const std::string reason =
      unsupported_reason(potential, HessianProjection::none);
    if (!reason.empty())
      throw std::invalid_argument("no matrix-free Hessian: " + reason);
    for (const auto &term : potential.terms())
      if (const auto *elastic =
            dynamic_cast<const ElasticTerm<dim> *>(term.get()))
        for (const auto &[id, model] : elastic->models())
          materials[id] = model;
      else if (auto inertia_term =
                 std::dynamic_pointer_cast<const InertiaTerm<dim>>(term))
        inertia = inertia_term;

    const dealii::Quadrature<1> quadrature_1d =
      disc.quadrature.get_tensor_basis()[0];
    n_q_points_1d = quadrature_1d.size();
    level_degrees = own_degree_only ? std::vector<unsigned int>{disc.fe.degree} :
                                      halved_degrees(disc.fe.degree);

    const unsigned int n = level_degrees.size();
    level_fe.resize(n);
    level_dofs.resize(n);
    level_constraints.resize(n);
    for (unsigned int l = 0; l + 1 < n; ++l)
      make_level(disc.triangulation, level_degrees[l], level_fe[l],
                 level_dofs[l], level_constraints[l],
                 [&](const auto &dofs, auto &constraints) {
                   add_clamped_faces(disc.dof_handler,
                                     disc.homogeneous_constraints, dofs,
                                     constraints);
                 });
    reinit_matrix_free(quadrature_1d);
  }

  template <int dim>
  MatrixFreeHessian<dim>::MatrixFreeHessian(
    const MatrixFreeHessian<dim>                     &fine,
    std::shared_ptr<const dealii::Triangulation<dim>> mesh,
    const bool                                        coarsest)
    : disc(fine.disc)
    , coarse_mesh(std::move(mesh))
    , coarse_mapping(std::make_unique<dealii::MappingQ<dim>>(1))
    , mapping(coarse_mapping.get())
    , materials(fine.materials)
    , inertia(fine.inertia)
    , level_degrees(coarsest ? halved_degrees(fine.level_degrees.back()) :
                               std::vector<unsigned int>{
                                 fine.level_degrees.back()})
    , n_q_points_1d(fine.n_q_points_1d)
  {
    const auto clamped = clamped_boundary_components(
      fine.dof_handler(fine.n_levels() - 1),
      fine.constraints(fine.n_levels() - 1), disc.communicator());
    level_fe.resize(n_levels());
    level_dofs.resize(n_levels());
    level_constraints.resize(n_levels());
    for (unsigned int l = 0; l < n_levels(); ++l)
      make_level(*coarse_mesh, level_degrees[l], level_fe[l], level_dofs[l],
                 level_constraints[l],
                 [&](const auto &dofs, auto &constraints) {
                   for (const auto &[id, components] : clamped)
                     dealii::DoFTools::make_zero_boundary_constraints(
                       dofs, id, constraints, dealii::ComponentMask(components));
                 });
    reinit_matrix_free(dealii::QGauss<1>(n_q_points_1d));
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::reinit_matrix_free(
    const dealii::Quadrature<1> &quadrature_1d)
  {
    std::vector<const dealii::DoFHandler<dim> *>           dofs;
    std::vector<const dealii::AffineConstraints<double> *> level_constraint;
    for (unsigned int l = 0; l < n_levels(); ++l)
      {
        dofs.push_back(&dof_handler(l));
        level_constraint.push_back(&constraints(l));
      }
    // Only the discretization's own space: its shared MatrixFree object.
    if (!coarse_mesh && n_levels() == 1)
      {
        matrix_free = disc.matrix_free();
        return;
      }
    typename dealii::MatrixFree<dim, double>::AdditionalData data;
    data.mapping_update_flags = dealii::update_values |
                                dealii::update_gradients |
                                dealii::update_JxW_values;
    auto own = std::make_shared<dealii::MatrixFree<dim, double>>();
    own->reinit(*mapping, dofs, level_constraint, quadrature_1d, data);
    matrix_free = own;
  }

  template <int dim>
  MatrixFreeHessian<dim>::~MatrixFreeHessian() = default;

  template <int dim>
  const dealii::DoFHandler<dim> &
  MatrixFreeHessian<dim>::dof_handler(const unsigned int level) const
  {
    return level + 1 == n_levels() && !coarse_mesh ? disc.dof_handler :
                                                     *level_dofs[level];
  }

  template <int dim>
  const dealii::AffineConstraints<double> &
  MatrixFreeHessian<dim>::constraints(const unsigned int level) const
  {
    return level + 1 == n_levels() && !coarse_mesh ?
             disc.homogeneous_constraints :
             level_constraints[level];
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::initialize_vector(const unsigned int level,
                                            LevelVector       &v) const
  {
    matrix_free_data().initialize_dof_vector(v, level);
  }

  template <int dim>
  std::vector<VectorType>
  MatrixFreeHessian<dim>::rigid_body_modes(const unsigned int level) const
  {
    return make_rigid_body_modes(*mapping, dof_handler(level));
  }

  template <int dim>
  std::size_t
  MatrixFreeHessian<dim>::cache_bytes() const
  {
    return (tangent.capacity() + density.capacity()) * sizeof(VA);
  }

  template <int dim>
  std::size_t
  MatrixFreeHessian<dim>::matrix_free_bytes() const
  {
    return matrix_free_data().memory_consumption();
  }

  template <int dim>
  template <typename Kernel>
  void
  MatrixFreeHessian<dim>::with_evaluator(const unsigned int level,
                                         const Kernel      &kernel) const
  {
    dispatch_degree(level_degrees[level], n_q_points_1d, kernel);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::linearize(const VectorType       &u,
                                    const HessianProjection projection)
  {
    initialize_vector(n_levels() - 1, ghosted_u);
    copy_owned(ghosted_u, u);
    linearize_ghosted(projection);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::linearize_level(const LevelVector      &u,
                                          const HessianProjection projection)
  {
    initialize_vector(n_levels() - 1, ghosted_u);
    ghosted_u.copy_locally_owned_data_from(u);
    linearize_ghosted(projection);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::linearize_ghosted(const HessianProjection projection)
  {
    const unsigned int fine      = n_levels() - 1;
    const unsigned int n_batches = matrix_free_data().n_cell_batches();
    const unsigned int n_q = dealii::Utilities::fixed_power<dim>(n_q_points_1d);
    ghosted_u.update_ghost_values();
    // The compact form where every model has it and nothing is projected.
    compact = projection == HessianProjection::none;
    for (const auto &[id, model] : materials)
      compact = compact && model->has_compact_tangent();
    const unsigned int entries = entries_per_point();
    tangent.assign(std::size_t(n_batches) * n_q * entries, VA(0.0));
    tangent.shrink_to_fit();
    density.assign(n_batches, VA(0.0));

    // One batch: F = I + grad u per lane and the model's tangent there
    // (submit_gradient/submit_value multiply by JxW).
    const auto linearize_batch = [&](auto &phi, const unsigned int batch) {
      phi.reinit(batch);
      // The iterate as it is: its boundary values are not zero.
      phi.read_dof_values_plain(ghosted_u);
      phi.evaluate(dealii::EvaluationFlags::gradients);
      const unsigned int n_lanes =
        matrix_free_data().n_active_entries_per_cell_batch(batch);
      std::array<const Material<dim> *, VA::size()> model{};
      for (unsigned int lane = 0; lane < n_lanes; ++lane)
        {
          const auto id =
            matrix_free_data().get_cell_iterator(batch, lane, fine)
              ->material_id();
          const auto it = materials.find(id);
          if (it == materials.end())
            throw std::invalid_argument("no material for material id " +
                                        std::to_string(id));
          model[lane]          = it->second.get();
          density[batch][lane] = inertia ? inertia->density(id) : 1.0;
        }
      for (unsigned int q = 0; q < n_q; ++q)
        {
          const auto grad = phi.get_gradient(q);
          VA *t = &tangent[(std::size_t(batch) * n_q + q) * entries];
          for (unsigned int lane = 0; lane < n_lanes; ++lane)
            {
              dealii::Tensor<2, dim> F;
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int J = 0; J < dim; ++J)
                  F[c][J] = (c == J ? 1.0 : 0.0) + grad[c][J][lane];
              cache_point_tangent(*model[lane], F, projection, compact, lane, t);
            }
        }
    };
    const auto linearize_batches = [&](const auto degree, const auto n_q_1d) {
      const auto range = [&](const unsigned int begin, const unsigned int end) {
        dealii::FEEvaluation<dim, decltype(degree)::value,
                             decltype(n_q_1d)::value, dim, double>
          phi(matrix_free_data(), fine);
        for (unsigned int batch = begin; batch < end; ++batch)
          linearize_batch(phi, batch);
      };
      dealii::parallel::apply_to_subranges(0u, n_batches, range, 8);
    };
    with_evaluator(fine, linearize_batches);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::release_tangent()
  {
    std::vector<VA>().swap(tangent);
    ghosted_u = LevelVector();
  }

  template <int dim>
  typename MatrixFreeHessian<dim>::PointData
  MatrixFreeHessian<dim>::point_data(const unsigned int batch) const
  {
    const unsigned int n_q = dealii::Utilities::fixed_power<dim>(n_q_points_1d);
    const double inertia_weight = inertia ? inertia->mass_weight() : 0.0;
    const unsigned int entries = entries_per_point();
    return {&tangent[std::size_t(batch) * n_q * entries], entries, compact,
            density[batch], inertia_weight + mass_shift};
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::vmult(const unsigned int level,
                                LevelVector       &dst,
                                const LevelVector &src) const
  {
    apply(level, dst, src, false);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::vmult_add(const unsigned int level,
                                    LevelVector       &dst,
                                    const LevelVector &src) const
  {
    apply(level, dst, src, true);
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::apply(const unsigned int level,
                                LevelVector       &dst,
                                const LevelVector &src,
                                const bool         add) const
  {
    AssertThrow(!tangent.empty(),
                dealii::ExcMessage("MatrixFreeHessian: linearize() first"));
    matrix_free_product<dim>(
      matrix_free_data(), level, level_degrees[level], n_q_points_1d, dst, src,
      [&](auto &phi) {
        integrate_hessian_action<dim>(phi,
                                      point_data(phi.get_current_cell_index()));
      },
      add);
    // Identity rows on the constraints (the cells leave them alone).
    for (const unsigned int i : matrix_free_data().get_constrained_dofs(level))
      dst.local_element(i) =
        (add ? dst.local_element(i) : 0.0) + src.local_element(i);
  }

  namespace
  {
    /** Whether every constraint of @p constraints (on every rank) is a
     * zero boundary value: then the condensed operator's diagonal is the
     * cells' diagonals summed on the free rows. Collective. */
    bool
    only_zero_values(const dealii::AffineConstraints<double> &constraints,
                     const MPI_Comm                           comm)
    {
      bool only = true;
      for (const auto &line : constraints.get_lines())
        only = only && line.entries.empty() && line.inhomogeneity == 0.0;
      return dealii::Utilities::MPI::min(only ? 1 : 0, comm) == 1;
    }

    /** The 1D indices of the lexicographic tensor-product index @p i with
     * @p n_1d entries per direction. */
    template <int dim>
    void
    split_index(unsigned int i, const unsigned int n_1d, unsigned int *i_1d)
    {
      for (unsigned int d = 0; d < dim; ++d, i /= n_1d)
        i_1d[d] = i % n_1d;
    }

    /**
     * N_a and grad N_a at the point with 1D indices @p q_1d, for the shape
     * @p a of the tensor-product tables @p shape: the 1D values and
     * derivatives multiplied, the reference gradient mapped by J^-T.
     */
    template <int dim, typename ShapeData, typename InverseJacobian>
    VA
    shape_value_and_gradient(const ShapeData       &shape,
                             const unsigned int     a,
                             const unsigned int    *q_1d,
                             const InverseJacobian &inverse_jacobian,
                             VA                    *grad)
    {
      const unsigned int n_dofs_1d = shape.fe_degree + 1;
      const unsigned int n_q_1d    = shape.n_q_points_1d;
      unsigned int       a_1d[dim];
      split_index<dim>(a, n_dofs_1d, a_1d);
      VA value = 1.0, reference[dim];
      for (unsigned int e = 0; e < dim; ++e)
        reference[e] = 1.0;
      for (unsigned int d = 0; d < dim; ++d)
        {
          const VA v = shape.shape_values[a_1d[d] * n_q_1d + q_1d[d]];
          const VA g = shape.shape_gradients[a_1d[d] * n_q_1d + q_1d[d]];
          value *= v;
          for (unsigned int e = 0; e < dim; ++e)
            reference[e] *= (e == d ? g : v);
        }
      for (unsigned int d = 0; d < dim; ++d)
        {
          grad[d] = 0.0;
          for (unsigned int e = 0; e < dim; ++e)
            grad[d] += inverse_jacobian[d][e] * reference[e];
        }
      return value;
    }

    /**
     * The diagonal of one cell batch's H in @p phi's dof values: for the
     * shape N_a of component c, sum over the points of JxW (grad N_a . A_cc
     * grad N_a + m rho N_a^2), A_cc the c-c block of the cached tangent,
     * with grad N_a = J^-T times its reference gradient from the 1D
     * tables. One pass over points and shapes instead of the operator on
     * each unit vector of the cell.
     */
    template <int dim, typename Evaluator, typename Data>
    void
    cell_diagonal(Evaluator &phi, const Data &data)
    {
      constexpr unsigned int n = dim * dim;
      const auto &shape = phi.get_shape_info().data[0];
      const unsigned int n_dofs_1d = shape.fe_degree + 1;
      const unsigned int n_q_1d    = shape.n_q_points_1d;
      const unsigned int n_shapes  = dealii::Utilities::fixed_power<dim>(n_dofs_1d);
      VA *out = phi.begin_dof_values();
      for (unsigned int i = 0; i < dim * n_shapes; ++i)
        out[i] = 0.0;
      for (const unsigned int q : phi.quadrature_point_indices())
        {
          unsigned int q_1d[dim];
          split_index<dim>(q, n_q_1d, q_1d);
          const auto inverse_jacobian = phi.inverse_jacobian(q);
          const VA   JxW = phi.JxW(q);
          const VA   mass = data.mass_coefficient * data.density * JxW;
          VA         A[n][n];
          expand_point_tangent<dim>(data.tangent + q * data.entries,
                                    data.compact, A);
          for (unsigned int a = 0; a < n_shapes; ++a)
            {
              VA       grad[dim];
              const VA value = shape_value_and_gradient<dim>(
                shape, a, q_1d, inverse_jacobian, grad);
              for (unsigned int c = 0; c < dim; ++c)
                {
                  VA sum = 0.0;
                  for (unsigned int J = 0; J < dim; ++J)
                    for (unsigned int L = 0; L < dim; ++L)
                      sum += A[c * dim + J][c * dim + L] * grad[J] * grad[L];
                  out[c * n_shapes + a] += sum * JxW + mass * value * value;
                }
            }
        }
    }

    /**
     * The full matrix of one cell batch's H, in @p phi's lexicographic dof
     * order (component-major), summed per point as cell_diagonal sums its
     * diagonal: entry (c a, d b) is the sum over the points of JxW
     * (grad N_a . A_cd grad N_b + delta_cd m rho N_a N_b). What
     * MatrixFreeTools::compute_matrix gets with one cell product per unit
     * vector, in one pass.
     */
    template <int dim, typename Evaluator, typename Data>
    void
    cell_matrix(Evaluator &phi, const Data &data, std::vector<VA> &matrix)
    {
      constexpr unsigned int n = dim * dim;
      const auto &shape = phi.get_shape_info().data[0];
      const unsigned int n_dofs_1d = shape.fe_degree + 1;
      const unsigned int n_q_1d    = shape.n_q_points_1d;
      const unsigned int n_shapes  = dealii::Utilities::fixed_power<dim>(n_dofs_1d);
      const unsigned int n_dofs    = dim * n_shapes;
      matrix.assign(std::size_t(n_dofs) * n_dofs, VA(0.0));
      std::vector<VA> value(n_shapes), grad(n_shapes * dim),
        weighted(n_shapes * n * dim); // (a, c, d, L): sum_J grad_a[J] A_cJdL
      for (const unsigned int q : phi.quadrature_point_indices())
        {
          unsigned int q_1d[dim];
          split_index<dim>(q, n_q_1d, q_1d);
          const auto inverse_jacobian = phi.inverse_jacobian(q);
          const VA   JxW  = phi.JxW(q);
          const VA   mass = data.mass_coefficient * data.density * JxW;
          VA         A[n][n];
          expand_point_tangent<dim>(data.tangent + q * data.entries,
                                    data.compact, A);
          for (unsigned int a = 0; a < n_shapes; ++a)
            {
              VA *g_a  = &grad[a * dim];
              value[a] = shape_value_and_gradient<dim>(shape, a, q_1d,
                                                       inverse_jacobian, g_a);
              VA *w = &weighted[a * n * dim];
              for (unsigned int c = 0; c < dim; ++c)
                for (unsigned int d = 0; d < dim; ++d)
                  for (unsigned int L = 0; L < dim; ++L)
                    {
                      VA sum = 0.0;
                      for (unsigned int J = 0; J < dim; ++J)
                        sum += g_a[J] * A[c * dim + J][d * dim + L];
                      w[(c * dim + d) * dim + L] = sum * JxW;
                    }
            }
          for (unsigned int a = 0; a < n_shapes; ++a)
            for (unsigned int b = a; b < n_shapes; ++b)
              {
                const VA  *w   = &weighted[a * n * dim];
                const VA  *g_b = &grad[b * dim];
                const VA   m   = mass * value[a] * value[b];
                for (unsigned int c = 0; c < dim; ++c)
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      VA sum = c == d ? m : VA(0.0);
                      for (unsigned int L = 0; L < dim; ++L)
                        sum += w[(c * dim + d) * dim + L] * g_b[L];
                      const unsigned int i = c * n_shapes + a,
                                         j = d * n_shapes + b;
                      matrix[std::size_t(i) * n_dofs + j] += sum;
                      if (a != b)
                        matrix[std::size_t(j) * n_dofs + i] += sum;
                    }
              }
        }
    }

    /** Adds every cell's matrix (cell_matrix with the batch's data from
     * @p point_data) into @p matrix through @p constraints, which are zero
     * boundary values only; @p phi is on the MatrixFree's dof handler
     * @p level. */
    template <int dim, typename Evaluator, typename PointDataOf>
    void
    add_cell_matrices(const dealii::MatrixFree<dim, double>   &matrix_free,
                      const unsigned int                       level,
                      const dealii::AffineConstraints<double> &constraints,
                      const PointDataOf                       &point_data,
                      Evaluator                               &phi,
                      MatrixType                              &matrix)
    {
      const auto &lexicographic = phi.get_shape_info().lexicographic_numbering;
      const unsigned int n_dofs = lexicographic.size();
      std::vector<VA>                              batch_matrix;
      dealii::FullMatrix<double>                   local(n_dofs, n_dofs);
      std::vector<dealii::types::global_dof_index> indices(n_dofs),
        lexicographic_indices(n_dofs);
      for (unsigned int b = 0; b < matrix_free.n_cell_batches(); ++b)
        {
          phi.reinit(b);
          cell_matrix<dim>(phi, point_data(b), batch_matrix);
          for (unsigned int lane = 0;
               lane < matrix_free.n_active_entries_per_cell_batch(b); ++lane)
            {
              for (unsigned int i = 0; i < n_dofs; ++i)
                for (unsigned int j = 0; j < n_dofs; ++j)
                  local(i, j) = batch_matrix[std::size_t(i) * n_dofs + j][lane];
              matrix_free.get_cell_iterator(b, lane, level)
                ->get_dof_indices(indices);
              for (unsigned int i = 0; i < n_dofs; ++i)
                lexicographic_indices[i] = indices[lexicographic[i]];
              constraints.distribute_local_to_global(local,
                                                     lexicographic_indices,
                                                     matrix);
            }
        }
    }
  } // namespace

  template <int dim>
  void
  MatrixFreeHessian<dim>::compute_diagonal(const unsigned int level,
                                           LevelVector       &diagonal) const
  {
    initialize_vector(level, diagonal);
    if (only_zero_values(constraints(level), disc.communicator()))
      {
        with_evaluator(level, [&](const auto degree, const auto n_q_1d) {
          VectorEvaluator<dim, decltype(degree), decltype(n_q_1d)> phi(
            matrix_free_data(), level);
          for (unsigned int b = 0; b < matrix_free_data().n_cell_batches(); ++b)
            {
              phi.reinit(b);
              cell_diagonal<dim>(phi, point_data(b));
              phi.distribute_local_to_global(diagonal);
            }
        });
        diagonal.compress(dealii::VectorOperation::add);
      }
    else
      matrix_free_diagonal<dim>(matrix_free_data(), level, level_degrees[level],
                                n_q_points_1d, diagonal, [&](auto &phi) {
                                  integrate_hessian_action<dim>(
                                    phi, point_data(phi.get_current_cell_index()));
                                });
    for (const unsigned int i : matrix_free_data().get_constrained_dofs(level))
      diagonal.local_element(i) = 1.0;
  }

  template <int dim>
  void
  MatrixFreeHessian<dim>::assemble(const unsigned int level,
                                   MatrixType        &matrix) const
  {
    const auto &dofs = dof_handler(level);
    const dealii::IndexSet owned = dofs.locally_owned_dofs();
    dealii::TrilinosWrappers::SparsityPattern pattern(
      owned, owned, dealii::DoFTools::extract_locally_relevant_dofs(dofs),
      disc.communicator());
    dealii::DoFTools::make_sparsity_pattern(dofs, pattern, constraints(level),
                                            false);
    pattern.compress();
    matrix.reinit(pattern);
    if (only_zero_values(constraints(level), disc.communicator()))
      {
        with_evaluator(level, [&](const auto degree, const auto n_q_1d) {
          VectorEvaluator<dim, decltype(degree), decltype(n_q_1d)> phi(
            matrix_free_data(), level);
          add_cell_matrices<dim>(
            matrix_free_data(), level, constraints(level),
            [this](const unsigned int b) { return point_data(b); }, phi, matrix);
        });
        matrix.compress(dealii::VectorOperation::add);
        return;
      }
    // Hanging nodes: the cell operator on each unit vector of a cell.
    const auto compute = [&](const auto degree, const auto n_q_1d) {
      using Evaluator = VectorEvaluator<dim, decltype(degree), decltype(n_q_1d)>;
      const std::function<void(Evaluator &)> local = [&](Evaluator &phi) {
        integrate_hessian_action<dim>(phi,
                                      point_data(phi.get_current_cell_index()));
      };
      dealii::MatrixFreeTools::compute_matrix(matrix_free_data(), constraints(level),
                                              matrix, local, level);
    };
    with_evaluator(level, compute);
    matrix.compress(dealii::VectorOperation::add);
  }

  template class MatrixFreeHessian<2>;
  template class MatrixFreeHessian<3>;
} // namespace vbe
