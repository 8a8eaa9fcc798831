// Google Benchmark of the cell passes of the incremental potential (value,
// gradient, Hessian, feasible step) on the bench cantilever mesh, Q1 and Q2,
// with 1 and 2 threads; and a streaming copy for the memory bandwidth they
// are compared with. bench/assembly/run.py turns its JSON into
// doc/assembly.md.
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

namespace
{
  using namespace vbe;

  /** The cantilever of bench/performance with every term, deformed. */
  struct Problem
  {
    explicit Problem(const unsigned int degree)
      : scene(make_scene(degree))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
      potential.add_term(std::make_shared<ElasticTerm<3>>(
        std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>{
          {0, create_material<3>("neo_hookean", scene.materials[0].constants)}}));
      auto inertia = std::make_shared<InertiaTerm<3>>(disc, rho, false);
      for (VectorType *v : {&u, &du, &gradient})
        disc.reinit_vector(*v);
      std::mt19937                           rng(1);
      std::uniform_real_distribution<double> uniform(-1e-3, 1e-3);
      for (VectorType *v : {&u, &du})
        {
          for (const auto i : v->locally_owned_elements())
            (*v)[i] = uniform(rng);
          v->compress(dealii::VectorOperation::insert);
        }
      disc.apply_boundary_values(0.0, u);
      inertia->set_step(0.01, u);
      potential.add_term(inertia);
      potential.add_term(std::make_shared<GravityTerm<3>>(
        dealii::Tensor<1, 3>({0, 0, -9.81}), rho));
      disc.reinit_matrix(hessian);
    }

    static Scene
    make_scene(const unsigned int degree)
    {
      // 80 x 16 x 16 Q1 cells (70k dofs) or 40 x 8 x 8 Q2 cells (70k dofs).
      const unsigned int k = degree == 1 ? 16 : 8;
      Scene              s;
      s.file                     = "assembly-benchmark";
      s.mesh.source              = "generator";
      s.mesh.generator_name      = "subdivided_hyper_rectangle";
      s.mesh.generator_arguments = std::to_string(5 * k) + ", " +
                                   std::to_string(k) + ", " + std::to_string(k) +
                                   " : 0, 0, 0 : 1, 0.2, 0.2 : true";
      s.discretization.fe_degree = degree;
      s.materials                = {MaterialParameters{0, "neo_hookean", {}}};
      s.boundary.clamped_ids     = {0};
      s.loads.gravity            = {0, 0, -9.81};
      return s;
    }

    Scene                   scene;
    Discretization<3>       disc;
    IncrementalPotential<3> potential;
    VectorType              u, du, gradient;
    MatrixType              hessian;
  };

  // Built once per degree; released before MPI (and p4est) finalize.
  std::unique_ptr<Problem> problems[2];

  Problem &
  problem(const unsigned int degree)
  {
    auto &p = problems[degree - 1];
    if (!p)
      p = std::make_unique<Problem>(degree);
    return *p;
  }

  // Arguments: degree, threads, pass (0 value, 1 gradient, 2 Hessian,
  // 3 feasible step bounded by 1, as Newton calls it).
  void
  cell_pass(benchmark::State &state)
  {
    const unsigned int degree  = state.range(0);
    const unsigned int threads = state.range(1);
    const int          pass    = state.range(2);
    Problem           &p       = problem(degree);
    dealii::MultithreadInfo::set_thread_limit(threads);
    for (auto _ : state)
      {
        if (pass == 3)
          benchmark::DoNotOptimize(p.potential.max_feasible_step(p.u, p.du, 1.0));
        else
          benchmark::DoNotOptimize(p.potential.evaluate(
            p.u,
            pass == 0 ? EvaluationLevel::value :
            pass == 1 ? EvaluationLevel::gradient :
                        EvaluationLevel::hessian,
            &p.gradient, &p.hessian));
      }
    const double cells = p.disc.triangulation.n_active_cells();
    state.counters["cells_per_second"] = benchmark::Counter(
      cells, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["dofs"]     = p.disc.dof_handler.n_dofs();
    state.counters["nonzeros"] = p.hessian.n_nonzero_elements();
  }

  // A streaming copy of 256 MB: the bandwidth a memory-bound pass would
  // run at.
  void
  stream_copy(benchmark::State &state)
  {
    std::vector<double> a(1 << 25, 1.0), b(1 << 25);
    for (auto _ : state)
      {
        std::copy(a.begin(), a.end(), b.begin());
        benchmark::ClobberMemory();
      }
    state.counters["bytes_per_second"] = benchmark::Counter(
      2.0 * sizeof(double) * a.size(), benchmark::Counter::kIsIterationInvariantRate);
  }
} // namespace

BENCHMARK(cell_pass)
  ->ArgsProduct({{1, 2}, {1, 2}, {0, 1, 2, 3}})
  ->Unit(benchmark::kMillisecond)
  ->MinTime(1.0);
BENCHMARK(stream_copy)->Unit(benchmark::kMillisecond)->MinTime(1.0);

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  for (auto &p : problems)
    p.reset();
  return 0;
}
