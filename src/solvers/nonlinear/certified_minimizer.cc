#include <vbe/solvers/nonlinear/certified_minimizer.h>
#include <vbe/solvers/nonlinear/saddle_escape.h>

#include <limits>

namespace vbe
{
  namespace
  {
    /** The work of @p again added to @p total, whose outcome becomes
     * again's (the later minimization decides the step). */
    void
    merge(MinimizerReport &total, const MinimizerReport &again)
    {
      MinimizerReport merged = again;
      merged.iterations += total.iterations;
      merged.linear_iterations += total.linear_iterations;
      merged.energy_evaluations += total.energy_evaluations;
      merged.hessian_evaluations += total.hessian_evaluations;
      merged.projected_fallbacks += total.projected_fallbacks;
      merged.regularized_fallbacks += total.regularized_fallbacks;
      merged.gradient_fallbacks += total.gradient_fallbacks;
      merged.feasibility_cuts += total.feasibility_cuts;
      merged.initial_energy        = total.initial_energy;
      merged.initial_gradient_norm = total.initial_gradient_norm;
      merged.saddle_escapes        = total.saddle_escapes;
      merged.history.insert(merged.history.begin(), total.history.begin(),
                            total.history.end());
      total = std::move(merged);
    }
  } // namespace

  template <int dim>
  CertifiedMinimizer<dim>::CertifiedMinimizer(
    std::unique_ptr<Minimizer<dim>>        backend_,
    std::unique_ptr<MinimumCertifier<dim>> certifier_,
    const CertificateParameters           &parameters_,
    const double                           length_scale_,
    const unsigned int                     max_halvings_)
    : backend(std::move(backend_))
    , certifier(std::move(certifier_))
    , parameters(parameters_)
    , length_scale(length_scale_)
    , max_halvings(max_halvings_)
  {}

  template <int dim>
  void
  CertifiedMinimizer<dim>::forget_reused_state()
  {
    backend->forget_reused_state();
    certifier->forget_reused_state();
  }

  template <int dim>
  MinimizerReport
  CertifiedMinimizer<dim>::minimize(const IncrementalPotential<dim> &potential,
                                    VectorType                      &u,
                                    const double                     time_step)
  {
    MinimizerReport report = backend->minimize(potential, u, time_step);
    // An iterate accepted unconverged (Newton's budget) is no stationary
    // point: nothing to certify.
    while (report.converged && !report.budget_exhausted)
      {
        const bool may_escape = report.saddle_escapes < parameters.escape_budget;
        // 'newton': the inertia of Newton's last factorization of the exact
        // Hessian, at the iterate before the accepted one (free); a saddle
        // is then certified again at the accepted iterate, with a direction.
        const int last_pivots =
          report.history.empty() ? -1 : report.history.back().negative_pivots;
        if (parameters.method == "newton" && last_pivots == 0)
          {
            report.negative_eigenvalues = 0;
            report.smallest_eigenvalue =
              std::numeric_limits<double>::quiet_NaN();
            break;
          }
        if (parameters.free_only && last_pivots < 0)
          break; // undecided: no factorization of this step to count
        MinimumCertificate certificate =
          certifier->certify(potential, u, may_escape);
        report.negative_eigenvalues = certificate.negative_eigenvalues;
        report.smallest_eigenvalue  = certificate.smallest_eigenvalue;
        if (!certificate.saddle() || !may_escape || !certificate.has_direction)
          break;
        const EscapeReport move =
          escape_saddle(potential, u, certificate.direction,
                        0.01 * length_scale, max_halvings);
        report.energy_evaluations += move.energy_evaluations;
        if (!move.moved)
          break;
        ++report.saddle_escapes;
        // The escape continues the step: judged against its start.
        backend->set_gradient_reference(report.initial_gradient_norm);
        backend->set_curvature_shift(-2.0 * certificate.smallest_eigenvalue);
        MinimizerReport again = backend->minimize(potential, u, time_step);
        backend->set_gradient_reference(0.0);
        backend->set_curvature_shift(0.0);
        merge(report, again);
      }
    return report;
  }

  template class CertifiedMinimizer<2>;
  template class CertifiedMinimizer<3>;
} // namespace vbe
