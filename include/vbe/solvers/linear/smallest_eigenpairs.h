#pragma once

#include <vbe/fem/discretization.h>

#include <functional>
#include <string>
#include <vector>

namespace vbe
{
  /** What smallest_eigenpairs() found. */
  struct EigenpairsReport
  {
    bool                    converged  = false;
    unsigned int            iterations = 0;
    std::vector<double>     values;  // ascending, the converged ones
    std::vector<VectorType> vectors; // B-normalized, as values
    std::string             message;
  };

  /** x = T b: an approximate inverse of a positive definite matrix. */
  using PreconditionerFunction =
    std::function<void(VectorType &x, const VectorType &b)>;

  /**
   * The @p n smallest eigenpairs of A v = lambda B v (A symmetric, maybe
   * indefinite; B symmetric positive definite) by Trilinos Anasazi's
   * LOBPCG, preconditioned by @p preconditioner (it should approximate
   * the inverse of a positive definite matrix close to A; LOBPCG needs it
   * symmetric positive definite), to the residual |A v - lambda B v| <=
   * @p tolerance |lambda| |v|. The start block is pseudo-random but a
   * function of the global dof index only, so that every run and every
   * number of ranks starts alike (@p start, where given, replaces its
   * first columns: a previous solve's vectors); each vector's sign is fixed likewise
   * (r.v >= 0 for a pseudo-random r of the global indices).
   */
  EigenpairsReport
  smallest_eigenpairs(const MatrixType              &A,
                      const MatrixType              &B,
                      const PreconditionerFunction  &preconditioner,
                      unsigned int                   n,
                      double                         tolerance,
                      unsigned int                   max_iterations,
                      const std::vector<VectorType> &start = {});
} // namespace vbe
