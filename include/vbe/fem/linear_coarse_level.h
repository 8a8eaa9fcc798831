#pragma once

#include <vbe/fem/discretization.h>

#include <memory>
#include <vector>

namespace vbe
{
  /**
   * @brief The coarse level of a p-multigrid: FE_Q(1)^dim on the mesh of a
   * higher-degree discretization.
   *
   * The prolongation P interpolates a Q1 field into Q_p (rows: Q_p dofs,
   * columns: Q1 dofs), so the Galerkin operator P^T H P is the Q1 Hessian
   * of the same energy up to quadrature. Constrained Q_p dofs get no coarse
   * correction: their rows of P are zero, except that a Q1 dof whose vertex
   * carries constrained Q_p dofs is mapped onto that dof alone, with weight
   * one. The condensed H has only a diagonal there, so P^T H P keeps a
   * positive diagonal and no coupling on those Q1 dofs, as the fine level
   * does.
   */
  struct LinearCoarseLevel
  {
    MatrixType              prolongation;
    /** Rigid-body modes of the Q1 space: the near-null space for ML. */
    std::vector<VectorType> rigid_body_modes;
    dealii::IndexSet        owned_dofs;
  };

  /** The Q1 level of @p fine (of degree >= 2). */
  template <int dim>
  std::shared_ptr<const LinearCoarseLevel>
  make_linear_coarse_level(const Discretization<dim> &fine);
} // namespace vbe
