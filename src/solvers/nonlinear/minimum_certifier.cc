#include <vbe/solvers/linear/smallest_eigenpairs.h>
#include <vbe/solvers/linear/inertia_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>
#include <vbe/solvers/nonlinear/minimum_certifier.h>

#include <algorithm>
#include <cmath>

namespace vbe
{
  template <int dim>
  MinimumCertifier<dim>::MinimumCertifier(
    const CertificateParameters  &parameters_,
    const LinearSolverParameters &linear_,
    MultigridData                 multigrid_,
    const MatrixType             &mass_matrix_,
    dealii::TimerOutput          *timer_)
    : parameters(parameters_)
    , linear(linear_)
    , multigrid(std::move(multigrid_))
    , mass_matrix(mass_matrix_)
    , timer(timer_)
  {
    // 'newton' is the CertifiedMinimizer's shortcut; where it does not
    // apply (no factorization of the last iterate), the exact count.
    // ('auto' is decided before, by resolve_certificate().)
    if (parameters.method == "newton")
      parameters.method = "inertia";
  }

  template <int dim>
  MinimumCertifier<dim>::~MinimumCertifier() = default;

  template <int dim>
  void
  MinimumCertifier<dim>::forget_reused_state()
  {
    matrices_ready = false;
    last_vectors.clear();
    inertia_solver.reset();
    preconditioner.reset();
  }

  template <int dim>
  MinimumCertificate
  MinimumCertifier<dim>::certify(const IncrementalPotential<dim> &potential,
                                 const VectorType                &u,
                                 const bool want_direction)
  {
    auto scope = time_section(timer, "minimum certificate");
    const Discretization<dim> &disc = potential.discretization();
    if (!matrices_ready)
      {
        disc.reinit_matrix(hessian);
        disc.reinit_matrix(projected);
        matrices_ready = true;
      }
    VectorType gradient;
    disc.reinit_vector(gradient);
    potential.evaluate(u, EvaluationLevel::hessian, &gradient, &hessian,
                       HessianProjection::none);
    MinimumCertificate certificate;
    certificate.method = parameters.method;
    // The pencil's large eigenvalues are of the order |H| / |M|; an
    // assembly with relative round-off eps in its entries moves every
    // eigenvalue by about eps times that. 1e-12 (4500 eps) of it is
    // round-off; a buckling mode's eigenvalue is far beyond (the column of
    // parameters/euler_buckling.prm: -1.7e-2 against 1e-4, 0.5% above the
    // critical load).
    certificate.threshold =
      1e-12 * hessian.linfty_norm() /
      std::max(mass_matrix.linfty_norm(), std::numeric_limits<double>::min());
    if (parameters.method == "inertia")
      {
        count_by_inertia(certificate);
        if (certificate.saddle() && want_direction)
          solve_eigenproblem(potential, u, false, certificate);
      }
    else
      solve_eigenproblem(potential, u, true, certificate);
    if (!want_direction)
      certificate.has_direction = false;
    return certificate;
  }

  template <int dim>
  void
  MinimumCertifier<dim>::count_by_inertia(MinimumCertificate &certificate)
  {
    if (!inertia_solver)
      inertia_solver = make_inertia_solver(linear);
    const LinearSolveReport factorization = inertia_solver->setup(hessian);
    if (!factorization.success || factorization.negative_pivots < 0)
      {
        certificate.message = "no inertia: " + factorization.message;
        return;
      }
    certificate.negative_eigenvalues = factorization.negative_pivots;
  }

  template <int dim>
  void
  MinimumCertifier<dim>::solve_eigenproblem(
    const IncrementalPotential<dim> &potential,
    const VectorType                &u,
    const bool                       count,
    MinimumCertificate              &certificate)
  {
    // The preconditioner: the scene's linear solver on the projected
    // Hessian, which is positive definite where H is close to being so.
    VectorType gradient;
    potential.discretization().reinit_vector(gradient);
    potential.evaluate(u, EvaluationLevel::hessian, &gradient, &projected,
                       HessianProjection::quadrature_point);
    if (!preconditioner)
      preconditioner = std::make_unique<LinearSolver>(
        linear, multigrid, SymmetricMatrixKind::positive_definite);
    const LinearSolveReport setup = preconditioner->setup(projected);
    if (!setup.success)
      {
        certificate.message = "preconditioner: " + setup.message;
        return;
      }
    // T = H_p^-1, inexactly with an iterative solver (CG to 1e-2): LOBPCG
    // with a single AMG cycle crawled on the slab's clustered bending
    // modes (300 iterations unconverged), with the inverse it converges in
    // tens, as inverse iteration would.
    const PreconditionerFunction apply = [&](VectorType       &x,
                                             const VectorType &b) {
      preconditioner->solve(x, b, 1e-2);
    };
    const EigenpairsReport pairs =
      smallest_eigenpairs(hessian, mass_matrix, apply, parameters.eigenvalues,
                          parameters.eigensolver_tolerance,
                          parameters.eigensolver_iterations, last_vectors);
    last_vectors = pairs.vectors;
    certificate.eigensolver_iterations = pairs.iterations;
    if (pairs.values.empty())
      {
        certificate.message = pairs.message + " (" +
                              std::to_string(pairs.iterations) +
                              " LOBPCG iterations)";
        return;
      }
    certificate.smallest_eigenvalue = pairs.values.front();
    if (count)
      {
        const int negative = static_cast<int>(
          std::count_if(pairs.values.begin(), pairs.values.end(),
                        [&](const double l) {
                          return l < -certificate.threshold;
                        }));
        // Converged values are Rayleigh quotients of the pencil: a
        // negative one proves a negative eigenvalue; a count of zero
        // needs the smallest one converged.
        certificate.negative_eigenvalues =
          negative > 0 || pairs.converged ? negative : -1;
        if (certificate.negative_eigenvalues < 0)
          certificate.message = pairs.message;
      }
    if (pairs.values.front() < -certificate.threshold)
      {
        certificate.direction = pairs.vectors.front();
        potential.discretization().homogeneous_constraints.distribute(
          certificate.direction);
        certificate.has_direction = true;
      }
  }

  template class MinimumCertifier<2>;
  template class MinimumCertifier<3>;
} // namespace vbe
