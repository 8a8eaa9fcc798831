#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>

#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <memory>

namespace vbe
{
  /**
   * @brief The condensed mass matrix M of 1/2 v^T M v: its product, its
   * scale and solves with it, from the assembled Trilinos matrix or,
   * where the Newton systems are matrix-free, from the cells by sum
   * factorization without ever forming it.
   *
   * The matrix is assembled on the first matrix() call (collective), so a
   * matrix-free run that never asks for it never holds the Q_p pattern's
   * worth of entries (at Q2 in 3D, about 2 kB per dof). Matrix-free,
   * constrained rows are the largest free diagonal entry times the
   * identity (the assembled matrix has a positive diagonal of deal.II's
   * choosing there: either way the rows decouple).
   */
  template <int dim>
  class MassOperator
  {
  public:
    /** @p kinetic: the potential 1/2 v^T M v (one InertiaTerm, dt = 1). */
    explicit MassOperator(const IncrementalPotential<dim> &kinetic);
    ~MassOperator();

    /** From now on every product, norm and solve is matrix-free (Q_p on
     * hexahedra with a tensor quadrature, consistent mass); throws
     * std::invalid_argument where that does not apply. */
    void
    use_matrix_free();

    bool
    is_matrix_free() const
    {
      return static_cast<bool>(matrix_free);
    }

    /** M v (owned vectors). */
    void
    vmult(VectorType &Mv, const VectorType &v) const;

    /** The scale of M against H's for the H + w M fallback: |M|_inf
     * assembled, the largest diagonal entry matrix-free (the matrix-free
     * Hessian's scale is its largest diagonal entry too). */
    double
    scale() const;

    /** The assembled matrix, assembled on the first call (collective). */
    const MatrixType &
    matrix() const;

    /** M a = f to a relative 1e-13 by Jacobi-preconditioned CG (M's
     * condition number does not grow with the mesh); constrained entries
     * of @p a are zero. */
    void
    solve(VectorType &a, const VectorType &f) const;

  private:
    using LevelVector = dealii::LinearAlgebra::distributed::Vector<double>;
    struct MatrixFreeData;

    /** dst = M src on the matrix-free partition. */
    void
    apply(LevelVector &dst, const LevelVector &src) const;

    const IncrementalPotential<dim>      &kinetic;
    const Discretization<dim>            &disc;
    mutable std::unique_ptr<MatrixType>   assembled;
    std::unique_ptr<MatrixFreeData>       matrix_free;
  };
} // namespace vbe
