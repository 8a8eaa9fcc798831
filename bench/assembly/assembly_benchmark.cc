// Google Benchmark of the cell passes of the incremental potential (value,
// gradient, Hessian, feasible step) on the bench cantilever mesh, Q1 and Q2,
// with 1 and 2 threads; and a streaming copy for the memory bandwidth they
// are compared with. bench/assembly/run.py turns its JSON into
// doc/assembly.md.
#include "deformed_cantilever.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

namespace
{
  using namespace vbe;

  /** The cantilever of bench/performance with every term, deformed:
   * 80 x 16 x 16 Q1 cells (70k dofs) or 40 x 8 x 8 Q2 cells (70k dofs). */
  struct Problem : vbe_test::DeformedCantilever
  {
    explicit Problem(const unsigned int degree)
      : DeformedCantilever(vbe_test::CantileverShape{
          degree, degree == 1 ? 80u : 40u, degree == 1 ? 16u : 8u,
          /*length*/ 1.0, /*width*/ 0.2, /*seed*/ 1, /*amplitude*/ 1e-3})
    {
      disc.reinit_vector(gradient);
      disc.reinit_matrix(hessian);
    }

    VectorType gradient;
    MatrixType hessian;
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
          benchmark::DoNotOptimize(p.potential.max_feasible_step(p.u, p.direction, 1.0));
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
