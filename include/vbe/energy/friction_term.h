#pragma once

#include <vbe/energy/contact_term.h>
#include <vbe/energy/energy_term.h>
#include <vbe/energy/time_dependent_term.h>

#include <memory>
#include <vector>

namespace vbe
{
  /**
   * @brief Lagged, smoothed Coulomb friction between the body and the
   * obstacles of a ContactTerm (IPC, Li et al. 2020, section 5):
   * D(x) = sum over contact nodes and obstacles of mu lambda f0(|u_t|),
   * with u_t = P (x - x_n) the slip in the tangent plane P = I - n n^T of
   * the node at x_n, lambda the barrier's normal force there, and f0 the
   * C1 smoothing of |u_t| below eps = eps_v dt (f0(y) = y above eps,
   * -y^3/(3 eps^2) + y^2/eps + eps/3 below). lambda and n are lagged: fixed
   * during a step, taken from x_n at its start, so that D is a potential
   * of x and each step stays a minimization. Its Hessian is positive
   * semi-definite everywhere. D is dissipation, not a stored energy: it is
   * in E_n but not in the reported energies. Obstacles are taken as fixed
   * in their tangent directions (planes move along their normal only).
   */
  template <int dim>
  class FrictionTerm : public EnergyTerm<dim>, public TimeDependentTerm<dim>
  {
  public:
    FrictionTerm(const Discretization<dim>               &discretization,
                 std::shared_ptr<const ContactTerm<dim>> contact,
                 double                                  coefficient,
                 double                                  slip_velocity);

    std::string
    name() const override
    {
      return "friction";
    }

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    void
    set_time(double) override
    {}

    /** Lags lambda, n and x_n of every contact node from @p u_n. */
    void
    begin_step(const VectorType &u_n, double dt) override;

    /** Adds the friction force of obstacle @p k on each contact node at
     * @p u (minus D's gradient of that obstacle, with the lagged state of
     * the last begin_step(); zero before the first) into @p force, an
     * owned vector; the caller compresses (add). */
    void
    add_nodal_forces(const VectorType &u, unsigned int k,
                     VectorType &force) const;

    /** f0(y) and f1(y) = f0'(y) for the smoothing width @p eps (tests). */
    static std::array<double, 2>
    smoothed_norm(double y, double eps);

  private:
    /** What is lagged of one node and one obstacle. */
    struct Lagged
    {
      double                 lambda = 0.0; // normal force at x_n
      dealii::Tensor<1, dim> n;            // obstacle normal at x_n
      dealii::Point<dim>     x_n;
    };
    const Discretization<dim>               &disc;
    std::shared_ptr<const ContactTerm<dim>> contact;
    double                                  mu;
    double                                  eps_v;
    double                                  eps = 0.0; // eps_v dt
    /** Per active cell index: per node, per obstacle. */
    std::vector<std::vector<Lagged>> lagged;
  };
} // namespace vbe
