#include <vbe/base/input_error.h>
#include <vbe/experiment/buckling.h>
#include <vbe/experiment/simulation.h>
#include <vbe/solvers/linear/inertia_solver.h>

#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // Negative eigenvalues of K_0 + lambda K_1 (the scratch matrix A).
    struct SturmCount
    {
      const MatrixType &K0, &K1;
      MatrixType       &A;
      LinearSolver     &mumps;
      unsigned int      factorizations = 0;

      int
      operator()(const double lambda)
      {
        A = 0.0; // keeps A's sparsity: MUMPS' analysis is done once
        A.add(1.0, K0);
        A.add(lambda, K1);
        ++factorizations;
        const LinearSolveReport r = mumps.setup(A);
        AssertThrow(r.success && r.negative_pivots >= 0,
                    dealii::ExcMessage("linear buckling: MUMPS gave no "
                                       "inertia: " + r.message));
        return r.negative_pivots;
      }
    };

    template <int dim>
    BucklingLoad
    buckling_load(const Scene &scene, const MPI_Comm comm)
    {
      if (!scene.time.quasi_static)
        throw InputError(scene.file, "Time/Quasi-static",
                         "vbe buckling needs a quasi-static scene (the "
                         "stiffness of the loaded body, without inertia)");
      if (!scene.boundary.prescribed_ids.empty())
        throw InputError(scene.file, "Boundary conditions/Prescribed boundary ids",
                         "vbe buckling needs dead loads on a body held by "
                         "clamps, not prescribed motion");
      Simulation<dim> sim(scene, comm);
      const double    t = scene.time.end_time;
      for (const auto &load : sim.dead_loads)
        load->set_time(t);
      VectorType u, g, u1;
      sim.disc.reinit_vector(u);
      sim.disc.reinit_vector(g);
      sim.disc.reinit_vector(u1);
      MatrixType K0, K1, A;
      sim.disc.reinit_matrix(K0);
      sim.disc.reinit_matrix(K1);
      sim.disc.reinit_matrix(A);
      // At u = 0 the gradient is -f (the elastic part vanishes there).
      sim.potential.evaluate(u, EvaluationLevel::hessian, &g, &K0);
      const std::unique_ptr<LinearSolver> mumps =
        make_inertia_solver(scene.linear);
      mumps->setup(K0);
      g *= -1.0;
      mumps->solve(u1, g);
      // +-eps u_1 with a largest displacement of 1e-6 of the body: the
      // central difference's error is of the order 1e-12 of K_1, and
      // round-off 1e-16 |K| / 1e-6 of it.
      const double eps =
        1e-6 * sim.disc.body_size() / std::max(u1.linfty_norm(), 1e-300);
      VectorType plus(u1), minus(u1);
      plus *= eps;
      minus *= -eps;
      sim.potential.evaluate(plus, EvaluationLevel::hessian, &g, &K1);
      sim.potential.evaluate(minus, EvaluationLevel::hessian, &g, &A);
      K1.add(-1.0, A);
      K1 *= 1.0 / (2.0 * eps);

      SturmCount   count{K0, K1, A, *mumps};
      BucklingLoad result;
      result.end_time = t;
      double lower = 0.0, upper = 1.0;
      int    above = count(upper);
      while (above == 0 && upper < 1e6)
        {
          lower = upper;
          upper *= 2.0;
          above = count(upper);
        }
      if (above == 0)
        {
          result.load_factor    = std::numeric_limits<double>::infinity();
          result.factorizations = count.factorizations;
          return result;
        }
      while (upper - lower > 1e-8 * upper)
        {
          const double middle = 0.5 * (lower + upper);
          const int    n      = count(middle);
          if (n == 0)
            lower = middle;
          else
            {
              upper = middle;
              above = n;
            }
        }
      result.load_factor    = 0.5 * (lower + upper);
      result.multiplicity   = above;
      result.factorizations = count.factorizations;
      return result;
    }
  } // namespace

  BucklingLoad
  linear_buckling_load(const Scene &scene, const MPI_Comm communicator)
  {
    return scene.dimension == 2 ? buckling_load<2>(scene, communicator) :
                                  buckling_load<3>(scene, communicator);
  }
} // namespace vbe
