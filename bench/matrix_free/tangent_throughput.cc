// The tangent's product H v: matrix-free (MatrixFreeHessian, the cached
// quadrature-point tangent) against the assembled sparse matrix, on the
// deformed bench cantilever (tests/support/deformed_cantilever.h).
// bench/matrix_free/run.py calls it and writes doc/matrix_free.md.
//
//   vbe_tangent_throughput DEGREE CELLS_ALONG PRODUCTS (matrix|matrix_free)
//
// Prints one JSON line: dofs, seconds per product (the fastest of three
// rounds of PRODUCTS products), dofs per second, the bytes the product
// reads per dof (the matrix's storage; the cached tangent and MatrixFree's
// index and mapping data) and the setup seconds (assembly or linearize).
// Plain std::chrono timing; one rank, the thread count of
// DEAL_II_NUM_THREADS (default: every core).
#include "deformed_cantilever.h"

#include <vbe/energy/matrix_free_hessian.h>

#include <deal.II/base/mpi.h>

#include <chrono>
#include <iostream>
#include <string>

namespace
{
  using namespace vbe;
  using Clock = std::chrono::steady_clock;

  double
  seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  template <typename Product>
  double
  fastest_product(const unsigned int products, const Product &product)
  {
    double best = 1e300;
    for (unsigned int round = 0; round < 3; ++round)
      {
        const auto start = Clock::now();
        for (unsigned int k = 0; k < products; ++k)
          product();
        best = std::min(best, seconds_since(start) / products);
      }
    return best;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  if (argc != 5)
    {
      std::cerr << "usage: vbe_tangent_throughput DEGREE CELLS_ALONG PRODUCTS "
                   "(matrix|matrix_free)\n";
      return 2;
    }
  const unsigned int degree   = std::stoi(argv[1]);
  const unsigned int along    = std::stoi(argv[2]);
  const unsigned int products = std::stoi(argv[3]);
  const std::string  mode     = argv[4];
  {
    vbe_test::DeformedCantilever problem(vbe_test::CantileverShape{
      degree, along, std::max(1u, along / 5), 1.0, 0.2, 1, 1e-3});
    const auto &disc = problem.disc;
    VectorType  v(problem.direction), product;
    disc.reinit_vector(product);
    double seconds = 0, setup = 0, bytes = 0;
    if (mode == "matrix")
      {
        MatrixType hessian;
        VectorType gradient;
        disc.reinit_vector(gradient);
        disc.reinit_matrix(hessian);
        const auto start = Clock::now();
        problem.potential.evaluate(problem.u, EvaluationLevel::hessian,
                                   &gradient, &hessian);
        setup   = seconds_since(start);
        seconds = fastest_product(products, [&]() { hessian.vmult(product, v); });
        bytes   = hessian.memory_consumption();
      }
    else
      {
        MatrixFreeHessian<3> hessian(problem.potential);
        const auto           start = Clock::now();
        hessian.linearize(problem.u, HessianProjection::none);
        setup = seconds_since(start);
        const unsigned int top = hessian.n_levels() - 1;
        LevelVector        src, dst;
        hessian.initialize_vector(top, src);
        hessian.initialize_vector(top, dst);
        std::copy(v.begin(), v.end(), src.begin());
        seconds = fastest_product(products,
                                  [&]() { hessian.vmult(top, dst, src); });
        bytes   = hessian.cache_bytes() + hessian.matrix_free_bytes();
      }
    const double n = disc.dof_handler.n_dofs();
    std::cout << "{\"mode\": \"" << mode << "\", \"degree\": " << degree
              << ", \"dofs\": " << n << ", \"seconds_per_product\": " << seconds
              << ", \"dofs_per_second\": " << n / seconds
              << ", \"bytes_per_dof\": " << bytes / n
              << ", \"setup_seconds\": " << setup << "}" << std::endl;
  }
  return 0;
}
