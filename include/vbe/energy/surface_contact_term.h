#pragma once

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/contact_parameters.h>
#include <vbe/energy/energy_term.h>
#include <vbe/energy/log_barrier.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/fem/contact_surface.h>
#include <vbe/fem/discretization.h>

#include <optional>
#include <utility>
#include <vector>

namespace vbe
{
  /** What the contact term between surface primitives adds at u. */
  struct SurfaceContactValue
  {
    double value    = 0.0; // the same on every rank
    bool   feasible = true;
    double min_distance = -1.0; // -1: no candidate pair
  };

  /**
   * @brief IPC contact between the surface primitives of the mesh, between
   * bodies and within one (issue 24): the barrier of pair_barrier.h on the
   * global vectors of the Discretization. Not yet a term of
   * IncrementalPotential: this is its evaluation, tested on its own.
   *
   * The surface is replicated (contact_surface.h), so each evaluation
   * gathers the displacement of its vertices on every rank (one all-reduce
   * of dim values per vertex), every rank evaluates every pair, and each
   * rank adds the gradient and Hessian rows it owns. Constrained dofs
   * (clamped, prescribed) get no rows and no columns, as in the cell
   * assembly's elimination. The Hessian's entries must be in the matrix's
   * pattern: couplings() names them, Discretization::reinit_matrix(m,
   * extra) makes such a pattern.
   */
  template <int dim>
  class SurfaceContactTerm
  {
  public:
    using Coupling = std::pair<dealii::types::global_dof_index,
                               dealii::types::global_dof_index>;

    /** @p stiffest_modulus: the largest Young's modulus (kappa = auto). */
    SurfaceContactTerm(const Discretization<dim> &disc,
                       const ContactParameters   &parameters,
                       double                     stiffest_modulus,
                       bool                       self_contact);

    /** x = X + u at every surface vertex, on every rank (collective). */
    std::vector<dealii::Point<dim>>
    positions(const VectorType &u) const;

    /** The barrier at @p u; up to @p level its gradient and Hessian added
     * into the owned rows of @p gradient and @p hessian (collective). */
    SurfaceContactValue
    add(const VectorType &u,
        EvaluationLevel   level,
        VectorType       *gradient,
        MatrixType       *hessian) const;

    /** The (owned row, column) entries the Hessian at @p u needs. */
    std::vector<Coupling>
    couplings(const VectorType &u) const;

    /** The largest a <= @p limit such that u + s dx has no contact for s
     * < a, by additive CCD of every candidate pair swept by the step
     * (infinity if the whole step is free). Collective. */
    double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit) const;

    const ContactSurface<dim> &
    surface() const
    {
      return contact_surface;
    }
    double
    barrier_distance() const
    {
      return d_hat;
    }

  private:
    /** The values of @p v at the surface vertices' dofs, on every rank. */
    std::vector<dealii::Tensor<1, dim>>
    gather(const VectorType &v) const;

    /** Whether a dof takes part in the assembly (not constrained). */
    bool
    free_dof(dealii::types::global_dof_index dof) const;

    const Discretization<dim>    &disc;
    const ContactSurface<dim>     contact_surface;
    const SurfaceWeights<dim>     weights;
    const double                  d_hat;
    const bool                    self_contact;
    std::optional<BarrierStiffness> kappa;
  };
} // namespace vbe
