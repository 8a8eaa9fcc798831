#include <vbe/solvers/nonlinear/rol_minimizer.h>

#include <deal.II/base/mpi.h>
#include <deal.II/optimization/rol/vector_adaptor.h>

#include <ROL_Objective.hpp>
#include <ROL_StatusTest.hpp>
#include <ROL_TypeU_LineSearchAlgorithm.hpp>
#include <ROL_TypeU_TrustRegionAlgorithm.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    constexpr double infinity = std::numeric_limits<double>::infinity();

    /**
     * deal.II's ROL adaptor, with reductions over all ranks (the adaptor's
     * own reduce() is local to each rank) and clones of this type.
     */
    class RolVector : public dealii::Rol::VectorAdaptor<VectorType>
    {
      using Base = dealii::Rol::VectorAdaptor<VectorType>;

    public:
      explicit RolVector(const Teuchos::RCP<VectorType> &vector)
        : Base(vector)
      {}

      Teuchos::RCP<ROL::Vector<double>>
      clone() const override
      {
        return Teuchos::rcp(
          new RolVector(Teuchos::rcp(new VectorType(*this->getVector()))));
      }

      double
      reduce(const ROL::Elementwise::ReductionOp<double> &op) const override
      {
        const double local = Base::reduce(op);
        const MPI_Comm comm = this->getVector()->get_mpi_communicator();
        switch (op.reductionType())
          {
            case ROL::Elementwise::REDUCE_MIN:
              return dealii::Utilities::MPI::min(local, comm);
            case ROL::Elementwise::REDUCE_MAX:
              return dealii::Utilities::MPI::max(local, comm);
            case ROL::Elementwise::REDUCE_SUM:
              return dealii::Utilities::MPI::sum(local, comm);
            default:
              throw std::logic_error("ROL asked for a logical reduction of "
                                     "a displacement vector");
          }
      }
    };

    const VectorType &
    vector_of(const ROL::Vector<double> &x)
    {
      return *Teuchos::dyn_cast<const dealii::Rol::VectorAdaptor<VectorType>>(x)
                .getVector();
    }

    VectorType &
    vector_of(ROL::Vector<double> &x)
    {
      return *Teuchos::dyn_cast<dealii::Rol::VectorAdaptor<VectorType>>(x)
                .getVector();
    }

    /** What the objective counts for the report. */
    struct ObjectiveCounts
    {
      unsigned int energy_evaluations  = 0;
      unsigned int hessian_evaluations = 0;
      unsigned int hessian_products    = 0;
      unsigned int solver_iterations   = 0;
      unsigned int infeasible_trials   = 0;
      unsigned int projected_fallbacks = 0;
      unsigned int accepted_steps      = 0;
    };

    /**
     * f(x) = (E(x) - E_0) / S for ROL, with the Hessian, its solver (for
     * precond and invHessVec) and an evaluation cache (ROL asks for the
     * value and then the gradient at the same point).
     */
    template <int dim>
    class PotentialObjective : public ROL::Objective<double>
    {
    public:
      struct Setup
      {
        const IncrementalPotential<dim> *potential;
        HessianProjection                projection;
        bool                             projected_solver_matrix;
        MatrixType                      *hessian;
        MatrixType                      *solver_matrix;
        bool                            *solver_matrix_ready; // allocated
        LinearSolver                    *solver;
        double                           krylov_tolerance;
        std::string                      method; // for the iteration log
        dealii::TimerOutput             *timer;
      };

      /** @p start_value and @p start_gradient: E and grad E at @p start,
       * which the caller has evaluated already. */
      PotentialObjective(const Setup          &setup,
                         const VectorType     &start,
                         const PotentialValue &start_value,
                         const VectorType     &start_gradient,
                         const double          scale)
        : s(setup)
        , disc(setup.potential->discretization())
        , start(start)
        , start_energy(start_value.value)
        , scale(scale)
      {
        for (VectorType *v : {&accepted, &cached_point, &cached_gradient,
                              &hessian_point, &solver_point, &work, &trial})
          disc.reinit_vector(*v);
        accepted         = start;
        cached_point     = start;
        cached_gradient  = start_gradient;
        cached_gradient /= scale;
        cached_value     = 0.0;
        cached_magnitude = start_value.magnitude / scale;
        cache_valid      = true;
        for (const auto &line : disc.homogeneous_constraints.get_lines())
          if (disc.owned_dofs.is_element(line.index))
            constrained.push_back(line.index);
      }

      double
      value(const ROL::Vector<double> &x, double &) override
      {
        displacement_of(x, trial);
        if (!cached_at(trial))
          evaluate_at(trial);
        return cached_value;
      }

      void
      gradient(ROL::Vector<double> &g, const ROL::Vector<double> &x,
               double &) override
      {
        displacement_of(x, trial);
        if (!cached_at(trial))
          evaluate_at(trial);
        vector_of(g) = cached_gradient;
      }

      void
      hessVec(ROL::Vector<double> &hv, const ROL::Vector<double> &v,
              const ROL::Vector<double> &x, double &) override
      {
        displacement_of(x, trial);
        assemble_hessian(trial);
        work = vector_of(v);
        zero_constrained(work);
        VectorType &out = vector_of(hv);
        s.hessian->vmult(out, work);
        zero_constrained(out);
        out /= scale;
        ++counts.hessian_products;
        ++products_since_setup;
      }

      void
      invHessVec(ROL::Vector<double> &hv, const ROL::Vector<double> &v,
                 const ROL::Vector<double> &x, double &) override
      {
        apply_inverse(hv, v, x, false);
      }

      void
      precond(ROL::Vector<double> &pv, const ROL::Vector<double> &v,
              const ROL::Vector<double> &x, double &) override
      {
        apply_inverse(pv, v, x, true);
      }

      void
      update(const ROL::Vector<double> &x, ROL::UpdateType type,
             int) override
      {
        if (type == ROL::UpdateType::Initial)
          displacement_of(x, accepted);
        if (type == ROL::UpdateType::Initial && cached_at(accepted))
          accepted_magnitude = cached_magnitude;
        if (type != ROL::UpdateType::Accept)
          return;
        displacement_of(x, trial);
        work = trial;
        work -= accepted;
        last_step = work.linfty_norm();
        accepted  = trial;
        ++counts.accepted_steps;
        IterationRecord record;
        record.iteration = counts.accepted_steps;
        record.max_step    = last_step;
        record.step_length = 1.0; // the line search's alpha: see set_step_length
        record.direction   = s.method;
        const unsigned int linear_work =
          counts.hessian_products + counts.solver_iterations;
        record.linear_iterations = linear_work - linear_work_at_accept;
        linear_work_at_accept    = linear_work;
        if (cached_at(trial))
          {
            accepted_magnitude   = cached_magnitude;
            record.energy_noise  = scale * accepted_noise();
            record.energy        = start_energy + scale * cached_value;
            record.gradient_norm = scale * cached_gradient.l2_norm();
          }
        history.push_back(record);
      }

      const VectorType &
      accepted_point() const
      {
        return accepted;
      }

      /** The line-search factor of the last accepted step (ROL's state
       * knows it; the status test, which sees that state, passes it on). */
      void
      set_step_length(const double alpha)
      {
        if (!history.empty())
          history.back().step_length = alpha;
      }

      /** E and grad E at @p point from the cache, if it holds them. */
      bool
      gradient_at(const VectorType &point, PotentialValue &value,
                  VectorType &gradient)
      {
        if (!cached_at(point) || !std::isfinite(cached_value))
          return false;
        value.value     = start_energy + scale * cached_value;
        value.feasible  = true;
        value.magnitude = scale * cached_magnitude;
        gradient        = cached_gradient;
        gradient *= scale;
        return true;
      }

      /** The round-off band of f at the accepted iterate (Newton's:
       * 100 eps times the summed size of E's pieces). */
      double
      accepted_noise() const
      {
        return 100 * std::numeric_limits<double>::epsilon() *
               accepted_magnitude;
      }

      /** max |dx| of the last accepted step (0 before any). */
      double last_step = 0.0;
      ObjectiveCounts              counts;
      std::vector<IterationRecord> history;

    private:
      /** x with its hanging-node values recomputed from the free ones. */
      void
      displacement_of(const ROL::Vector<double> &x, VectorType &out)
      {
        out = vector_of(x);
        out -= start;
        disc.homogeneous_constraints.distribute(out);
        out += start;
      }

      void
      zero_constrained(VectorType &v) const
      {
        for (const auto i : constrained)
          v[i] = 0.0;
        v.compress(dealii::VectorOperation::insert);
      }

      bool
      cached_at(const VectorType &point)
      {
        return cache_valid && same(point, cached_point);
      }

      // Value and gradient together: a trial point is usually accepted,
      // and its gradient is asked for next.
      void
      evaluate_at(const VectorType &point)
      {
        cached_point = point;
        cache_valid  = true;
        // Feasible along the whole segment from the accepted iterate, as
        // the other backends' steps are: no jump across J = 0 or through
        // an obstacle between two feasible ends.
        work = point;
        work -= accepted;
        if (work.linfty_norm() > 0)
          {
            auto scope = time_section(s.timer, "line search");
            if (s.potential->max_feasible_step(accepted, work, 1.0) <= 1.0)
              return refuse();
          }
        PotentialValue v;
        {
          auto scope = time_section(s.timer, "assembly");
          v = s.potential->evaluate(point, EvaluationLevel::gradient,
                                    &cached_gradient);
        }
        ++counts.energy_evaluations;
        if (!v.feasible || !std::isfinite(v.value) ||
            !std::isfinite(cached_gradient.l2_norm()))
          return refuse();
        cached_value     = (v.value - start_energy) / scale;
        cached_magnitude = v.magnitude / scale;
        cached_gradient /= scale;
      }

      void
      refuse()
      {
        ++counts.infeasible_trials;
        cached_value    = infinity;
        cached_gradient = std::numeric_limits<double>::quiet_NaN();
      }

      bool
      same(const VectorType &a, const VectorType &b)
      {
        work = a;
        work -= b;
        return work.linfty_norm() == 0.0;
      }

      void
      assemble_hessian(const VectorType &point)
      {
        if (hessian_ready && same(point, hessian_point))
          return;
        VectorType gradient;
        disc.reinit_vector(gradient);
        PotentialValue v;
        {
          auto scope = time_section(s.timer, "assembly");
          v = s.potential->evaluate(point, EvaluationLevel::hessian, &gradient,
                                    s.hessian, s.projection);
        }
        ++counts.hessian_evaluations;
        if (!v.feasible)
          throw std::runtime_error("the Hessian was asked for at an "
                                   "infeasible point");
        hessian_point = point;
        hessian_ready = true;
      }

      void
      set_up_solver(const VectorType &point)
      {
        if (solver_ready && same(point, solver_point))
          return;
        const MatrixType *matrix = s.hessian;
        if (projected)
          {
            if (!*s.solver_matrix_ready)
              {
                disc.reinit_matrix(*s.solver_matrix);
                *s.solver_matrix_ready = true;
              }
            VectorType gradient;
            disc.reinit_vector(gradient);
            auto scope = time_section(s.timer, "assembly");
            s.potential->evaluate(point, EvaluationLevel::hessian, &gradient,
                                  s.solver_matrix,
                                  HessianProjection::quadrature_point);
            ++counts.hessian_evaluations;
            matrix = s.solver_matrix;
          }
        else
          assemble_hessian(point);
        auto scope = time_section(s.timer, "linear setup");
        // ROL's CG iterations with the last preconditioner decide, as an
        // inner CG's would, whether a lagged AMG hierarchy is rebuilt.
        if (products_since_setup > 0)
          s.solver->report_outer_iterations(products_since_setup,
                                            s.krylov_tolerance);
        products_since_setup = 0;
        const LinearSolveReport r = s.solver->setup(*matrix);
        if (!r.success)
          throw std::runtime_error("linear solver setup failed (" + r.message +
                                   ")");
        solver_point = point;
        solver_ready = true;
      }

      void
      apply_inverse(ROL::Vector<double> &out, const ROL::Vector<double> &v,
                    const ROL::Vector<double> &x, const bool one_cycle)
      {
        displacement_of(x, trial);
        set_up_solver(trial);
        work = vector_of(v);
        zero_constrained(work);
        VectorType       &result = vector_of(out);
        LinearSolveReport r;
        {
          auto scope = time_section(s.timer, "linear solve");
          r = one_cycle ? s.solver->apply_preconditioner(result, work) :
                          s.solver->solve(result, work);
        }
        if (!r.success)
          throw std::runtime_error("linear solve failed (" + r.message + ")");
        counts.solver_iterations += r.iterations;
        zero_constrained(result);
        // v^T M^-1 v <= 0: the inverse of an indefinite Hessian, which
        // ROL's CG cannot use (it returns a zero step, which ROL accepts)
        // and whose Newton step need not descend. From here on, this
        // minimization uses the projected Hessian for it.
        if (!projected && s.projection == HessianProjection::none &&
            !(work * result > 0))
          {
            projected    = true;
            solver_ready = false;
            ++counts.projected_fallbacks;
            return apply_inverse(out, v, x, one_cycle);
          }
        result *= scale;
      }

      const Setup                s;
      const Discretization<dim> &disc;
      const VectorType           start;
      const double               start_energy, scale;
      std::vector<dealii::types::global_dof_index> constrained;
      VectorType accepted, cached_point, cached_gradient, hessian_point,
        solver_point, work, trial;
      double cached_value  = 0.0, cached_magnitude = 1.0;
      double accepted_magnitude = 1.0;
      bool   cache_valid   = false;
      bool   hessian_ready = false;
      bool   solver_ready  = false;
      bool   projected     = s.projected_solver_matrix;
      unsigned int products_since_setup = 0;
      // Hessian products and solver iterations at the last accept.
      unsigned int linear_work_at_accept = 0;
    };

    /**
     * Backtracking on f with Newton's rule where f's round-off hides the
     * decrease: Armijo's condition, or, when f(x + a s) - f(x) lies within
     * the round-off band of f, a drop of |grad f| (by half for the full
     * step). ROL's own backtracking needs Armijo alone, which near the
     * minimizer compares noise with noise (doc/solvers.md measures both).
     */
    template <int dim>
    class RoundoffBacktracking : public ROL::LineSearch_U<double>
    {
    public:
      RoundoffBacktracking(ROL::ParameterList            &list,
                           const PotentialObjective<dim> &objective,
                           const NonlinearSolverParameters &parameters)
        : ROL::LineSearch_U<double>(list)
        , objective(objective)
        , parameters(parameters)
      {}

      void
      initialize(const ROL::Vector<double> &x,
                 const ROL::Vector<double> &g) override
      {
        ROL::LineSearch_U<double>::initialize(x, g);
        trial    = x.clone();
        gradient = g.clone();
      }

      void
      run(double &alpha, double &fval, int &ls_neval, int &ls_ngrad,
          const double &gs, const ROL::Vector<double> &s,
          const ROL::Vector<double> &x, ROL::Objective<double> &obj) override
      {
        double tol = std::sqrt(ROL::ROL_EPSILON<double>());
        ls_neval   = 0;
        ls_ngrad   = 0;
        const double f0    = fval;
        const double noise = objective.accepted_noise();
        obj.gradient(*gradient, x, tol); // the cached one at x
        const double g0 = gradient->norm();
        alpha           = 1.0;
        for (unsigned int k = 0; k <= parameters.max_backtracking_steps;
             ++k, alpha *= parameters.backtracking_factor)
          {
            trial->set(x);
            trial->axpy(alpha, s);
            obj.update(*trial, ROL::UpdateType::Trial);
            fval = obj.value(*trial, tol);
            ++ls_neval;
            if (!std::isfinite(fval))
              continue;
            if (fval <= f0 + parameters.armijo_constant * alpha * gs)
              return;
            if (fval - f0 <= noise)
              {
                obj.gradient(*gradient, *trial, tol);
                ++ls_ngrad;
                const double g = gradient->norm();
                if (g <= (k == 0 ? 0.5 : 1.0) * g0 && !(k > 0 && g >= g0))
                  return;
              }
          }
        alpha = 0.0; // no step: the status test reports the failure
        fval  = f0;
      }

    private:
      const PotentialObjective<dim>   &objective;
      const NonlinearSolverParameters &parameters;
      ROL::Ptr<ROL::Vector<double>>    trial, gradient;
    };

    /** The scene's convergence test as ROL's stopping rule. */
    template <int dim>
    class CommonStatusTest : public ROL::StatusTest<double>
    {
    public:
      CommonStatusTest(const ConvergenceTest         &convergence,
                       PotentialObjective<dim>       &objective,
                       const double                   scale,
                       const double                   initial_gradient_norm,
                       const double                   time_step,
                       const unsigned int             max_iterations,
                       const bool                     newton_type,
                       const bool                     trust_region,
                       const unsigned int             line_search_limit)
        : convergence(convergence)
        , objective(objective)
        , scale(scale)
        , initial_gradient_norm(initial_gradient_norm)
        , time_step(time_step)
        , max_iterations(max_iterations)
        , newton_type(newton_type)
        , trust_region(trust_region)
        , line_search_limit(line_search_limit)
      {}

      // true: go on.
      bool
      check(ROL::AlgorithmState<double> &state) override
      {
        const double g = state.gnorm * scale;
        const bool   stepped = objective.counts.accepted_steps > 0;
        if (!std::isfinite(g))
          return stop("the gradient is not finite");
        if (convergence.gradient_converged(g, initial_gradient_norm) ||
            (stepped &&
             convergence.step_converged(objective.last_step, time_step)))
          return stop("converged", true);
        // The Type-U algorithms (the only ones run here) pass their own
        // state, whose searchSize is the radius or the line-search step.
        const auto &typed =
          static_cast<const ROL::TypeU::AlgorithmState<double> &>(state);
        if (!trust_region && objective.counts.accepted_steps > accepted_seen)
          objective.set_step_length(typed.searchSize);
        accepted_seen = objective.counts.accepted_steps;
        // ROL takes no step (length 0) when its line search runs out of
        // evaluations.
        if (!trust_region && stepped && typed.searchSize == 0)
          return stop("the line search found no decrease in " +
                      std::to_string(line_search_limit) + " evaluations");
        // As in Newton: a Newton-type correction at the round-off of the
        // coordinates is the minimizer to machine precision.
        const double roundoff =
          1e-13 * std::max(convergence.length_scale,
                           objective.accepted_point().linfty_norm());
        if (newton_type && stepped && objective.last_step > 0 &&
            objective.last_step <= roundoff)
          return stop("converged (step at round-off)", true);
        if (state.iter >= static_cast<int>(max_iterations))
          return stop("no convergence in " + std::to_string(max_iterations) +
                      " iterations (|g| = " + std::to_string(g) + ")");
        // The radius is in ROL's trust-region norm (the preconditioner's
        // for truncated CG): judged against the first trial step's length.
        if (first_step == 0 && state.iter > 0 && std::isfinite(state.snorm))
          first_step = state.snorm;
        if (trust_region && typed.searchSize < 1e-12 * first_step)
          return stop("the trust-region radius fell below 1e-12 of the "
                      "first trial step");
        return true;
      }

      bool        converged = false;
      std::string reason    = "ROL stopped";

    private:
      bool
      stop(const std::string &why, const bool success = false)
      {
        reason    = why;
        converged = success;
        return false;
      }

      const ConvergenceTest         &convergence;
      PotentialObjective<dim>       &objective;
      const double                   scale, initial_gradient_norm, time_step;
      const unsigned int             max_iterations;
      const bool                     newton_type, trust_region;
      unsigned int                   accepted_seen = 0;
      double                         first_step    = 0.0;
      const unsigned int             line_search_limit;
    };

    /** ROL's parameter list for @p settings. */
    ROL::ParameterList
    rol_parameter_list(const NonlinearSolverParameters &parameters)
    {
      const RolParameters &settings = parameters.rol;
      ROL::ParameterList   list;
      auto &general = list.sublist("General");
      general.set("Output Level", static_cast<int>(settings.output_level));
      auto &krylov = general.sublist("Krylov");
      krylov.set("Type", std::string("Conjugate Gradients"));
      // ROL stops its CG at min(absolute, relative |r_0|): purely relative.
      krylov.set("Absolute Tolerance", std::numeric_limits<double>::max());
      krylov.set("Relative Tolerance", settings.krylov_tolerance);
      krylov.set("Iteration Limit", static_cast<int>(settings.krylov_iterations));
      auto &secant = general.sublist("Secant");
      secant.set("Type", std::string("Limited-Memory BFGS"));
      secant.set("Maximum Storage", static_cast<int>(settings.lbfgs_memory));

      auto &region = list.sublist("Step").sublist("Trust Region");
      region.set("Subproblem Solver", settings.rol_subproblem_name());
      // ROL's own estimate from the Cauchy point falls back to |grad f| on
      // the scaled f (measured: 13 iterations instead of 3 near
      // incompressibility), so the scene sets it; 0: unbounded.
      region.set("Initial Radius", settings.initial_radius > 0 ?
                                     settings.initial_radius :
                                     std::numeric_limits<double>::max());
      region.set("Maximum Radius", settings.maximum_radius > 0 ?
                                     settings.maximum_radius :
                                     infinity);

      auto &search = list.sublist("Step").sublist("Line Search");
      search.set("Function Evaluation Limit",
                 static_cast<int>(parameters.max_backtracking_steps));
      search.set("Sufficient Decrease Tolerance", parameters.armijo_constant);
      search.sublist("Descent Method").set("Type", settings.rol_direction_name());
      auto &method = search.sublist("Line-Search Method");
      method.set("Type", settings.rol_line_search_name());
      method.set("Backtracking Rate", parameters.backtracking_factor);
      search.sublist("Curvature Condition")
        .set("Type", std::string("Null Curvature Condition"));
      return list;
    }

    std::string
    method_name(const RolParameters &settings)
    {
      return settings.step == "trust_region" ?
               "trust region (" + settings.subproblem + ")" :
               "line search (" + settings.direction + ")";
    }
  } // namespace

  template <int dim>
  RolMinimizer<dim>::RolMinimizer(const NonlinearSolverParameters &parameters_,
                                  const LinearSolverParameters &linear_parameters,
                                  const ConvergenceTest        &convergence_,
                                  MultigridData                 multigrid,
                                  dealii::TimerOutput          *timer_)
    : parameters(parameters_)
    , convergence(convergence_)
    , linear_solver(linear_parameters,
                    std::move(multigrid),
                    parameters_.rol.solver_matrix == "projected" ?
                      SymmetricMatrixKind::positive_definite :
                      matrix_kind_of(hessian_projection_from_name(
                        parameters_.hessian_projection)))
    , timer(timer_)
  {}

  template <int dim>
  MinimizerReport
  RolMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                              VectorType                      &u,
                              const double                     time_step)
  {
    const auto &disc = potential.discretization();
    const auto  projection =
      hessian_projection_from_name(parameters.hessian_projection);
    const bool projected_solver_matrix =
      parameters.rol.solver_matrix == "projected" &&
      projection == HessianProjection::none;
    if (!matrices_ready)
      {
        disc.reinit_matrix(hessian);
        matrices_ready = true;
      }

    MinimizerReport report;
    VectorType      gradient;
    disc.reinit_vector(gradient);
    const std::optional<PotentialValue> start_value =
      evaluate_start(potential, u, convergence, timer, gradient, report);
    if (!report.history.empty())
      report.history.back().direction = method_name(parameters.rol);
    if (!start_value)
      return report;
    const PotentialValue &start = *start_value;

    const double scale = std::max(start.magnitude, 1e-300);
    const typename PotentialObjective<dim>::Setup setup{
      &potential,      projection,
      projected_solver_matrix, &hessian,
      &solver_matrix,  &solver_matrix_ready,
      &linear_solver,  parameters.rol.krylov_tolerance,
      method_name(parameters.rol), timer};
    PotentialObjective<dim> objective(setup, u, start, gradient, scale);
    const RolParameters &settings = parameters.rol;
    const bool newton_type = settings.step == "trust_region" ?
                               settings.subproblem != "cauchy_point" :
                               settings.direction == "newton" ||
                                 settings.direction == "newton_krylov";
    auto status = Teuchos::rcp(new CommonStatusTest<dim>(
      convergence, objective, scale, report.initial_gradient_norm, time_step,
      parameters.max_iterations, newton_type, settings.step == "trust_region",
      parameters.max_backtracking_steps));

    ROL::ParameterList list =
      rol_parameter_list(parameters);
    RolVector x(Teuchos::rcp(new VectorType(u)));
    const auto g = x.clone();
    const bool talk =
      settings.output_level > 0 &&
      dealii::Utilities::MPI::this_mpi_process(disc.communicator()) == 0;
    std::ostream silent(nullptr);
    std::ostream &out = talk ? std::cout : silent;
    std::string failure;
    int         rol_iterations = 0;
    try
      {
        std::unique_ptr<ROL::TypeU::Algorithm<double>> algorithm;
        if (settings.step == "trust_region")
          algorithm =
            std::make_unique<ROL::TypeU::TrustRegionAlgorithm<double>>(list);
        else if (settings.line_search == "roundoff_backtracking")
          algorithm = std::make_unique<ROL::TypeU::LineSearchAlgorithm<double>>(
            list, ROL::nullPtr,
            Teuchos::rcp(
              new RoundoffBacktracking<dim>(list, objective, parameters)));
        else
          algorithm =
            std::make_unique<ROL::TypeU::LineSearchAlgorithm<double>>(list);
        algorithm->setStatusTest(status, false);
        algorithm->run(x, *g, objective, out);
        rol_iterations = algorithm->getState()->iter;
      }
    catch (const std::exception &e)
      {
        failure = e.what();
      }

    // Judge the last accepted iterate by the common measure.
    const VectorType &result = objective.accepted_point();
    PotentialValue    final_value;
    if (!objective.gradient_at(result, final_value, gradient))
      {
        auto scope  = time_section(timer, "assembly");
        final_value = potential.evaluate(result, EvaluationLevel::gradient,
                                         &gradient);
        ++report.energy_evaluations;
      }
    const ObjectiveCounts &counts = objective.counts;
    report.energy_evaluations += counts.energy_evaluations;
    report.hessian_evaluations = counts.hessian_evaluations;
    report.linear_iterations   = counts.hessian_products + counts.solver_iterations;
    report.feasibility_cuts    = counts.infeasible_trials;
    report.projected_fallbacks = counts.projected_fallbacks;
    report.iterations          = static_cast<unsigned int>(
      std::max(rol_iterations, static_cast<int>(counts.accepted_steps)));
    for (const auto &record : objective.history)
      report.history.push_back(record);
    report.final_energy  = final_value.value;
    report.gradient_norm = final_value.feasible ? gradient.l2_norm() : infinity;
    report.max_step_over_dt = objective.last_step / time_step;
    // The status test's verdict (step and round-off tests) or the
    // gradient test at the result.
    report.converged =
      final_value.feasible && failure.empty() &&
      (status->converged ||
       convergence.gradient_converged(report.gradient_norm,
                                      report.initial_gradient_norm));
    if (report.converged)
      {
        u             = result;
        report.reason = status->reason == "ROL stopped" ? "converged" :
                                                          status->reason;
        return report;
      }
    report.reason = "ROL " + method_name(settings) + ": ";
    report.reason += failure.empty() ? status->reason : failure;
    if (report.reason.find(" iterations") == std::string::npos)
      report.reason += " after " + std::to_string(report.iterations) +
                       " iterations";
    if (counts.infeasible_trials > 0)
      report.reason += "; " + std::to_string(counts.infeasible_trials) +
                       " trial points were infeasible (J <= 0 or an "
                       "obstacle on the way) and refused";
    return report;
  }

  template class RolMinimizer<2>;
  template class RolMinimizer<3>;
} // namespace vbe
