// The cell passes run on threads (WorkStream) with a serial copier in cell
// order, so the sums are formed in the same order whatever the thread
// count. What still changes is the last bits of each cell's geometry:
// deal.II's FEValues reuses the Jacobians of the previous cell on a
// translated copy of it, and which cells a thread meets in a row depends on
// the thread count. So value, gradient, Hessian and feasible step with two
// threads must equal those with one to round-off: a relative 1e-12 (the
// geometry differs by a few eps, amplified by cancellation in psi near
// F = I at most by |E pieces| / |E| ~ 1e2 here). And 'Solver = auto'
// resolves as documented.

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/linear/linear_solver.h>

#include <deal.II/base/multithread_info.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace
{
  using namespace vbe;

  struct Evaluation
  {
    PotentialValue      value;
    std::vector<double> gradient, hessian_times_d;
    double              feasible_step = 0;
  };

  /** A Q2 cantilever with every term, at a random deformation. */
  struct Fixture
  {
    Fixture()
      : scene(make_scene())
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
      potential.add_term(std::make_shared<ElasticTerm<3>>(
        std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>{
          {0, create_material<3>("neo_hookean", scene.materials[0].constants)}}));
      auto inertia = std::make_shared<InertiaTerm<3>>(disc, rho, false);
      VectorType chi;
      for (VectorType *v : {&u, &d, &chi})
        disc.reinit_vector(*v);
      std::mt19937                           rng(3);
      std::uniform_real_distribution<double> uniform(-0.01, 0.01);
      for (VectorType *v : {&u, &d, &chi})
        {
          for (const auto i : v->locally_owned_elements())
            (*v)[i] = uniform(rng);
          v->compress(dealii::VectorOperation::insert);
        }
      disc.apply_boundary_values(0.0, u);
      disc.homogeneous_constraints.set_zero(d);
      inertia->set_step(0.01, chi);
      potential.add_term(inertia);
      potential.add_term(std::make_shared<GravityTerm<3>>(
        dealii::Tensor<1, 3>({0, 0, -9.81}), rho));
    }

    static Scene
    make_scene()
    {
      Scene s;
      s.file                     = "unit-test";
      s.dimension                = 3;
      s.mesh.source              = "generator";
      s.mesh.generator_name      = "subdivided_hyper_rectangle";
      s.mesh.generator_arguments = "8, 3, 3 : 0, 0, 0 : 1, 0.3, 0.3 : true";
      s.discretization.fe_degree = 2;
      s.materials                = {MaterialParameters{0, "neo_hookean", {}}};
      s.boundary.clamped_ids     = {0};
      s.loads.gravity            = {0, 0, -9.81};
      return s;
    }

    Evaluation
    evaluate_with_threads(const unsigned int threads)
    {
      dealii::MultithreadInfo::set_thread_limit(threads);
      VectorType g, Hd, step(d);
      disc.reinit_vector(g);
      disc.reinit_vector(Hd);
      MatrixType H;
      disc.reinit_matrix(H);
      Evaluation e;
      e.value = potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
      H.vmult(Hd, d);
      for (const auto i : g.locally_owned_elements())
        {
          e.gradient.push_back(g[i]);
          e.hessian_times_d.push_back(Hd[i]);
        }
      step *= 100.0; // large enough that J = 0 lies within reach
      e.feasible_step = potential.max_feasible_step(u, step);
      dealii::MultithreadInfo::set_thread_limit(1);
      return e;
    }

    Scene                   scene;
    Discretization<3>       disc;
    IncrementalPotential<3> potential;
    VectorType              u, d;
  };

  TEST(ThreadedAssembly, SameNumbersOnOneAndTwoThreads)
  {
    if (std::thread::hardware_concurrency() < 2)
      GTEST_SKIP() << "one core: nothing to compare";
    Fixture          f;
    const Evaluation one = f.evaluate_with_threads(1);
    const Evaluation two = f.evaluate_with_threads(2);
    ASSERT_TRUE(one.value.feasible);
    const auto near = [](const double a, const double b, const double scale) {
      EXPECT_NEAR(a, b, 1e-12 * scale);
    };
    near(one.value.value, two.value.value, one.value.magnitude);
    near(one.value.magnitude, two.value.magnitude, one.value.magnitude);
    near(one.value.min_J, two.value.min_J, 1.0);
    for (unsigned int t = 0; t < one.value.term_values.size(); ++t)
      near(one.value.term_values[t], two.value.term_values[t],
           one.value.magnitude);
    const auto max_abs = [](const std::vector<double> &v) {
      double m = 0;
      for (const double x : v)
        m = std::max(m, std::abs(x));
      return m;
    };
    ASSERT_EQ(one.gradient.size(), two.gradient.size());
    for (unsigned int i = 0; i < one.gradient.size(); ++i)
      {
        near(one.gradient[i], two.gradient[i], max_abs(one.gradient));
        near(one.hessian_times_d[i], two.hessian_times_d[i],
             max_abs(one.hessian_times_d));
      }
    near(one.feasible_step, two.feasible_step, one.feasible_step);
    EXPECT_TRUE(std::isfinite(one.feasible_step));
  }

  TEST(LinearSolverChoice, AutoResolvesByProblemSize)
  {
    LinearSolverParameters p;
    p.solver = "auto";
    LinearProblemSize size;
    size.n_dofs = auto_direct_dof_limit(size) - 1;
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "mumps");
    size.n_dofs = auto_direct_dof_limit(size);
    const auto large = resolve_linear_solver(p, size);
    EXPECT_EQ(large.solver, "cg");
    EXPECT_EQ(large.preconditioner, "amg");
    size.degree = 2; // Q2: the p-multigrid (doc/solvers.md)
    EXPECT_EQ(resolve_linear_solver(p, size).preconditioner, "pmg");
    size.degree = 1;
    p.auto_direct_limit = 50000; // the entry overrides the measured limit
    size.n_dofs         = 49999;
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "mumps");
    p.solver = "klu"; // an explicit choice is kept
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "klu");
  }
} // namespace
