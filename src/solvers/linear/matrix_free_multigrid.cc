#include <vbe/energy/matrix_free_loops.h>
#include <vbe/solvers/linear/amg.h>
#include <vbe/solvers/linear/matrix_free_multigrid.h>

#include <deal.II/distributed/repartitioning_policy_tools.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/vector_memory.h>
#include <deal.II/multigrid/mg_base.h>
#include <deal.II/multigrid/mg_coarse.h>
#include <deal.II/multigrid/mg_matrix.h>
#include <deal.II/multigrid/mg_smoother.h>
#include <deal.II/multigrid/mg_transfer_global_coarsening.h>
#include <deal.II/multigrid/multigrid.h>

#include <Epetra_MultiVector.h>

#include <cmath>

namespace vbe
{
  namespace
  {
    /** One level of the hierarchy as the multigrid classes see it. */
    template <int dim>
    class LevelOperator : public dealii::Subscriptor
    {
    public:
      LevelOperator() = default;
      LevelOperator(const MatrixFreeHessian<dim> &hessian,
                    const unsigned int            level)
        : hessian(&hessian)
        , level(level)
      {}

      void
      vmult(LevelVector &dst, const LevelVector &src) const
      {
        hessian->vmult(level, dst, src);
      }
      void
      Tvmult(LevelVector &dst, const LevelVector &src) const
      {
        vmult(dst, src); // H is symmetric
      }
      void
      vmult_add(LevelVector &dst, const LevelVector &src) const
      {
        hessian->vmult_add(level, dst, src);
      }
      void
      Tvmult_add(LevelVector &dst, const LevelVector &src) const
      {
        vmult_add(dst, src);
      }
      dealii::types::global_dof_index
      m() const
      {
        return hessian->dof_handler(level).n_dofs();
      }
      dealii::types::global_dof_index
      n() const
      {
        return m();
      }
      /** Chebyshev asks for entries only when it has no diagonal: it
       * always gets one here. */
      double
      el(const unsigned int, const unsigned int) const
      {
        AssertThrow(false, dealii::ExcMessage("a matrix-free level has no entries"));
        return 0;
      }
      void
      initialize_dof_vector(LevelVector &v) const
      {
        hessian->initialize_vector(level, v);
      }

    private:
      const MatrixFreeHessian<dim> *hessian = nullptr;
      unsigned int                  level   = 0;
    };

    /** ML V-cycles (P-multigrid coarse cycles) on the assembled Q1 level. */
    class AmgCoarseSolve : public dealii::MGCoarseGridBase<LevelVector>
    {
    public:
      void
      operator()(const unsigned int,
                 LevelVector       &dst,
                 const LevelVector &src) const override
      {
        copy_owned(rhs, src);
        apply_amg_cycles(amg, matrix, cycles, solution, rhs, scratch[0],
                         scratch[1]);
        copy_owned(dst, solution);
      }

      MatrixType                                matrix;
      dealii::TrilinosWrappers::PreconditionAMG amg;
      std::unique_ptr<Epetra_MultiVector>       null_space;
      std::vector<VectorType>                   rigid_body_modes;
      mutable VectorType                        rhs, solution, scratch[2];
      unsigned int                              cycles = 1;
    };
  } // namespace

  dealii::types::global_dof_index
  auto_matrix_free_dof_limit(const LinearProblemSize &size)
  {
    // Q2 bench cantilever, two ranks (doc/matrix_free.md): matrix-free took
    // 0.46x of the assembled Hessian's time per step at 70k dofs and 0.50x
    // at 526k (and 0.6x at 10k on one rank). From 50k on 'auto' takes it;
    // below, a step costs well under a second either way and the shipped
    // Q2 scenes (all below) keep the assembled path's bits and its
    // diagnostics (MUMPS inertia, direct fallbacks).
    (void)size;
    return 50000;
  }

  template <int dim>
  MatrixFreeChoice
  choose_matrix_free(const LinearSolverParameters    &parameters,
                     const LinearSolverParameters    &resolved,
                     const LinearProblemSize         &size,
                     const IncrementalPotential<dim> &potential,
                     const HessianProjection          projection,
                     const std::string               &backend,
                     const bool                       counts_inertia)
  {
    MatrixFreeChoice choice;
    if (parameters.matrix_free == "off")
      return choice;
    if (backend != "newton")
      choice.refusal = "it needs Nonlinear solver/Backend = newton";
    else if (parameters.solver != "auto" && parameters.solver != "cg")
      choice.refusal = "it is CG: it needs Solver = cg or auto, not " +
                       parameters.solver;
    else if (counts_inertia)
      choice.refusal = "Certificate check = every_iteration counts the "
                       "pivots of an assembled Hessian";
    else
      choice.refusal =
        MatrixFreeHessian<dim>::unsupported_reason(potential, projection);
    if (!choice.refusal.empty())
      return choice;
    if (parameters.matrix_free == "on")
      choice.use = true;
    else
      {
        const dealii::types::global_dof_index limit =
          parameters.matrix_free_limit > 0 ? parameters.matrix_free_limit :
                                             auto_matrix_free_dof_limit(size);
        // An explicit Solver = cg keeps its Preconditioner: 'auto' decides
        // only what 'Solver = auto' leaves to vbe.
        choice.use = size.degree >= 2 && parameters.solver == "auto" &&
                     resolved.solver == "cg" && size.n_dofs >= limit;
      }
    return choice;
  }

  template MatrixFreeChoice
  choose_matrix_free(const LinearSolverParameters &,
                     const LinearSolverParameters &,
                     const LinearProblemSize &,
                     const IncrementalPotential<2> &,
                     HessianProjection,
                     const std::string &,
                     bool);
  template MatrixFreeChoice
  choose_matrix_free(const LinearSolverParameters &,
                     const LinearSolverParameters &,
                     const LinearProblemSize &,
                     const IncrementalPotential<3> &,
                     HessianProjection,
                     const std::string &,
                     bool);

  template <int dim>
  class MatrixFreeMultigrid<dim>::Levels
  {
  public:
    using Smoother =
      dealii::PreconditionChebyshev<LevelOperator<dim>,
                                    LevelVector,
                                    dealii::DiagonalMatrix<LevelVector>>;
    using Transfer = dealii::MGTransferGlobalCoarsening<dim, LevelVector>;
    using Hessians = std::vector<std::unique_ptr<MatrixFreeHessian<dim>>>;

    /** The levels of @p meshes (coarsest first: Q1 to Q_p on the
     * coarsest, Q_p on the others), then Q_p on the discretization's mesh;
     * without @p meshes, Q1 to Q_p there. */
    Levels(const MatrixFreeHessian<dim> &fine, const Hessians &meshes)
      : meshes(meshes)
    {
      for (const auto &mesh : meshes)
        for (unsigned int l = 0; l < mesh->n_levels(); ++l)
          level_of.emplace_back(mesh.get(), l);
      for (unsigned int l = meshes.empty() ? 0 : fine.n_levels() - 1;
           l < fine.n_levels(); ++l)
        level_of.emplace_back(&fine, l);
      const unsigned int top = level_of.size() - 1;
      operators.resize(0, top);
      two_level_transfers.resize(0, top);
      for (unsigned int l = 0; l <= top; ++l)
        operators[l] = LevelOperator<dim>(hessian(l), local(l));
      for (unsigned int l = 1; l <= top; ++l)
        two_level_transfers[l].reinit(hessian(l).dof_handler(local(l)),
                                      hessian(l - 1).dof_handler(local(l - 1)),
                                      hessian(l).constraints(local(l)),
                                      hessian(l - 1).constraints(local(l - 1)));
      transfer = std::make_unique<Transfer>(
        two_level_transfers, [this](const unsigned int level, LevelVector &v) {
          initialize_vector(level, v);
        });
      coarse.rigid_body_modes = hessian(0).rigid_body_modes(0);
      const auto &owned = hessian(0).dof_handler(0).locally_owned_dofs();
      const MPI_Comm comm = fine.discretization().communicator();
      coarse.rhs.reinit(owned, comm);
      coarse.solution.reinit(owned, comm);
      for (auto &v : coarse.scratch)
        v.reinit(owned, comm);
    }

    /** The coarser meshes' tangents at @p u (the finest level's vector)
     * interpolated down the hierarchy. */
    void
    linearize_meshes(const VectorType &u, const HessianProjection projection)
    {
      if (meshes.empty())
        return;
      LevelVector fine_u, coarse_u;
      initialize_vector(top(), fine_u);
      copy_owned(fine_u, u);
      // meshes[m]'s finest degree is level m + (the coarsest's levels - 1):
      // one level per mesh above the coarsest, whose lower degrees need no
      // displacement.
      const unsigned int first = meshes.front()->n_levels() - 1;
      for (unsigned int m = meshes.size(); m-- > 0;)
        {
          initialize_vector(first + m, coarse_u);
          two_level_transfers[first + m + 1].interpolate(coarse_u, fine_u);
          meshes[m]->linearize_level(coarse_u, projection);
          fine_u.swap(coarse_u);
        }
    }

    /** Diagonals, Chebyshev bounds, the coarsest matrix and its AMG. */
    void
    setup(const LinearSolverParameters &parameters, double &largest_diagonal,
          const bool record_diagonal)
    {
      dealii::MGLevelObject<typename Smoother::AdditionalData> data(0, top());
      for (unsigned int l = 0; l <= top(); ++l)
        {
          auto diagonal = std::make_shared<dealii::DiagonalMatrix<LevelVector>>();
          if (l > 0)
            {
              hessian(l).compute_diagonal(local(l), diagonal->get_vector());
              if (l == top() && record_diagonal)
                largest_diagonal = diagonal->get_vector().linfty_norm();
              for (auto &d : diagonal->get_vector())
                d = 1.0 / d;
            }
          else
            {
              // Not smoothed: the coarse solve replaces it.
              initialize_vector(0, diagonal->get_vector());
              diagonal->get_vector() = 1.0;
            }
          data[l].preconditioner      = diagonal;
          data[l].degree              = l > 0 ? parameters.pmg_smoother_degree : 1;
          data[l].smoothing_range     = parameters.pmg_smoothing_range;
          data[l].eig_cg_n_iterations = l > 0 ? 12 : 0;
          if (l == 0)
            {
              data[l].max_eigenvalue = 1;
              data[l].eig_cg_n_iterations = 0;
            }
        }
      smoother.initialize(operators, data);

      hessian(0).assemble(0, coarse.matrix);
      coarse.cycles = parameters.pmg_coarse_cycles;
      LinearSolverParameters coarse_parameters = parameters;
      coarse_parameters.amg_smoother_sweeps    = parameters.pmg_coarse_sweeps;
      initialize_amg(coarse.amg, coarse.matrix, coarse.rigid_body_modes,
                     coarse_parameters, coarse.null_space);

      level_matrices = std::make_unique<dealii::mg::Matrix<LevelVector>>(operators);
      multigrid      = std::make_unique<dealii::Multigrid<LevelVector>>(
        *level_matrices, coarse, *transfer, smoother, smoother, 0, top());
      preconditioner = std::make_unique<
        dealii::PreconditionMG<dim, LevelVector, Transfer>>(
        hessian(top()).dof_handler(local(top())), *multigrid, *transfer);
    }

    LinearSolveReport
    solve(VectorType &x, const VectorType &b, const LinearSolverParameters &parameters,
          const double tolerance)
    {
      LevelVector rhs, solution;
      initialize_vector(top(), rhs);
      initialize_vector(top(), solution);
      copy_owned(rhs, b);
      LinearSolveReport     report;
      dealii::SolverControl control(parameters.max_iterations,
                                    tolerance * rhs.l2_norm(), false, false);
      try
        {
          dealii::SolverCG<LevelVector>(control).solve(operators[top()], solution,
                                                       rhs, *preconditioner);
        }
      catch (const std::exception &)
        {
          report.iterations = control.last_step();
          report.message    = "matrix-free cg did not converge in " +
                           std::to_string(control.last_step()) +
                           " iterations (residual " +
                           std::to_string(control.last_value()) + ")";
          return report;
        }
      copy_owned(x, solution);
      report.iterations = control.last_step();
      report.success    = std::isfinite(solution.l2_norm());
      if (!report.success)
        report.message = "matrix-free cg produced a non-finite solution";
      return report;
    }

  private:
    unsigned int
    top() const
    {
      return level_of.size() - 1;
    }
    /** The operator of multigrid level @p l, and its level there. */
    const MatrixFreeHessian<dim> &
    hessian(const unsigned int l) const
    {
      return *level_of[l].first;
    }
    unsigned int
    local(const unsigned int l) const
    {
      return level_of[l].second;
    }
    void
    initialize_vector(const unsigned int l, LevelVector &v) const
    {
      hessian(l).initialize_vector(local(l), v);
    }

    const Hessians                                             &meshes;
    std::vector<std::pair<const MatrixFreeHessian<dim> *, unsigned int>>
                                                                level_of;
    dealii::MGLevelObject<LevelOperator<dim>>                   operators;
    dealii::MGLevelObject<dealii::MGTwoLevelTransfer<dim, LevelVector>>
                                                                two_level_transfers;
    std::unique_ptr<Transfer>                                   transfer;
    dealii::MGSmootherPrecondition<LevelOperator<dim>, Smoother, LevelVector>
                                                                smoother;
    AmgCoarseSolve                                              coarse;
    std::unique_ptr<dealii::mg::Matrix<LevelVector>>            level_matrices;
    std::unique_ptr<dealii::Multigrid<LevelVector>>             multigrid;
    std::unique_ptr<dealii::PreconditionMG<dim, LevelVector, Transfer>>
                                                                preconditioner;
  };

  namespace
  {
    /** Whether @p disc's mesh is a p4est forest refined uniformly from its
     * coarse mesh, with straight-sided cells: then the coarser meshes are
     * multigrid levels ('Matrix free mesh levels'). */
    template <int dim>
    bool
    has_mesh_hierarchy(const Discretization<dim> &disc)
    {
      const auto *forest =
        dynamic_cast<const dealii::parallel::distributed::Triangulation<dim> *>(
          &disc.triangulation);
      return forest != nullptr && forest->n_global_levels() >= 2 &&
             !forest->has_hanging_nodes() && disc.mapping_degree() == 1;
    }

    /**
     * The tangents on the meshes @p fine's mesh was refined from, coarsest
     * first (Q1 to Q_p on the coarsest, Q_p on the others), or none
     * without a hierarchy (then Q_p/2, ..., Q1 on the mesh itself are the
     * lower levels). Collective.
     */
    template <int dim>
    std::vector<std::unique_ptr<MatrixFreeHessian<dim>>>
    coarser_mesh_levels(const MatrixFreeHessian<dim> &fine, const bool wanted)
    {
      std::vector<std::unique_ptr<MatrixFreeHessian<dim>>> levels;
      const auto &disc = fine.discretization();
      if (!wanted || !has_mesh_hierarchy(disc))
        return levels;
      // Each coarser mesh as a fully distributed triangulation of its own
      // cells, on the partition the coarsening leaves (DefaultPolicy); the
      // overload without a policy keeps copies of the finer meshes, whose
      // storage coarsen_global() does not give back (15 MB per rank at
      // 526k Q2 dofs).
      const dealii::Triangulation<dim> &finest = disc.triangulation;
      auto meshes = dealii::MGTransferGlobalCoarseningTools::
        create_geometric_coarsening_sequence(
          finest, dealii::RepartitioningPolicyTools::DefaultPolicy<dim>(),
          false /* no repartitioning of the mesh itself */);
      meshes.pop_back(); // the mesh itself
      for (auto &mesh : meshes)
        levels.push_back(std::make_unique<MatrixFreeHessian<dim>>(
          fine, mesh, levels.empty()));
      return levels;
    }
  } // namespace

  template <int dim>
  MatrixFreeMultigrid<dim>::MatrixFreeMultigrid(
    const IncrementalPotential<dim> &potential,
    const LinearSolverParameters    &parameters_)
    : parameters(parameters_)
    , operator_levels(std::make_unique<MatrixFreeHessian<dim>>(
        potential,
        parameters_.matrix_free_mesh_levels &&
          has_mesh_hierarchy(potential.discretization())))
    , mesh_levels(coarser_mesh_levels(*operator_levels,
                                      parameters_.matrix_free_mesh_levels))
    , levels(std::make_unique<Levels>(*operator_levels, mesh_levels))
    , reuse(parameters_)
  {}

  template <int dim>
  MatrixFreeMultigrid<dim>::~MatrixFreeMultigrid() = default;

  template <int dim>
  void
  MatrixFreeMultigrid<dim>::linearize(const VectorType       &u,
                                      const HessianProjection projection)
  {
    operator_levels->linearize(u, projection);
    levels->linearize_meshes(u, projection);
    linearized = true;
  }

  template <int dim>
  void
  MatrixFreeMultigrid<dim>::release_tangent()
  {
    operator_levels->release_tangent();
    for (auto &mesh : mesh_levels)
      mesh->release_tangent();
    dealii::GrowingVectorMemory<LevelVector>::release_unused_memory();
  }

  template <int dim>
  LinearSolveReport
  MatrixFreeMultigrid<dim>::setup(const double mass_shift)
  {
    LinearSolveReport report;
    report.success = true;
    operator_levels->set_mass_shift(mass_shift);
    for (auto &mesh : mesh_levels)
      mesh->set_mass_shift(mass_shift);
    // Like the AMG of the assembled path, the smoothers' diagonals and
    // bounds and the coarse AMG are kept across linearizations (the
    // operator they precondition is always the current one) until the CG
    // iterations per decade grow past 'AMG rebuild factor' times those
    // after the last rebuild, or a solve with them fails.
    const bool same_shift = ready && mass_shift == prepared_shift;
    const bool rebuild =
      linearized ? reuse.rebuild_due(!same_shift) : !same_shift;
    linearized = false;
    if (!rebuild)
      return report;
    return build(mass_shift);
  }

  template <int dim>
  LinearSolveReport
  MatrixFreeMultigrid<dim>::build(const double mass_shift)
  {
    LinearSolveReport report;
    ready = false;
    reuse.rebuilt();
    try
      {
        levels->setup(parameters, largest_diagonal, mass_shift == 0.0);
      }
    catch (const std::exception &e)
      {
        report.message = "matrix-free multigrid setup failed: " +
                         std::string(e.what());
        return report;
      }
    ready          = true;
    prepared_shift = mass_shift;
    report.success = true;
    return report;
  }

  template <int dim>
  LinearSolveReport
  MatrixFreeMultigrid<dim>::solve(VectorType       &x,
                                  const VectorType &b,
                                  const double      relative_tolerance)
  {
    const double tolerance =
      relative_tolerance > 0 ? relative_tolerance : parameters.relative_tolerance;
    return reuse.solve_or_rebuild(
      [&]() { return levels->solve(x, b, parameters, tolerance); },
      [&]() { return build(prepared_shift); }, tolerance);
  }

  template class MatrixFreeMultigrid<2>;
  template class MatrixFreeMultigrid<3>;
} // namespace vbe
