#include <vbe/energy/mass_operator.h>
#include <vbe/energy/matrix_free_loops.h>

#include <deal.II/lac/diagonal_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <algorithm>
#include <stdexcept>

namespace vbe
{
  using VA = dealii::VectorizedArray<double>;

  template <int dim>
  struct MassOperator<dim>::MatrixFreeData
  {
    // The discretization's, shared with the energy and the Hessian.
    std::shared_ptr<const dealii::MatrixFree<dim, double>> shared;
    const dealii::MatrixFree<dim, double>                 &data;
    explicit MatrixFreeData(const Discretization<dim> &disc)
      : shared(disc.matrix_free())
      , data(*shared)
    {}
    unsigned int                    degree        = 1;
    unsigned int                    n_q_points_1d = 2;
    /** rho per cell batch (per lane): the density is constant in a cell. */
    std::vector<VA>                 density;
    /** M's diagonal; the constrained rows' value on those rows. */
    LevelVector                     diagonal;
    double                          constrained_diagonal = 1.0;

    /** rho v at each point of a cell batch whose values @p phi holds. */
    template <typename Evaluator>
    void
    integrate_mass(Evaluator &phi) const
    {
      phi.evaluate(dealii::EvaluationFlags::values);
      const VA rho = density[phi.get_current_cell_index()];
      for (const unsigned int q : phi.quadrature_point_indices())
        phi.submit_value(rho * phi.get_value(q), q);
      phi.integrate(dealii::EvaluationFlags::values);
    }
  };

  namespace
  {
    /** The inertia term of the potential 1/2 v^T M v. */
    template <int dim>
    std::shared_ptr<const InertiaTerm<dim>>
    kinetic_term(const IncrementalPotential<dim> &kinetic)
    {
      for (const auto &term : kinetic.terms())
        if (auto inertia = std::dynamic_pointer_cast<const InertiaTerm<dim>>(term))
          return inertia;
      throw std::invalid_argument("MassOperator: the kinetic potential has "
                                  "no inertia term");
    }
  } // namespace

  template <int dim>
  MassOperator<dim>::MassOperator(const IncrementalPotential<dim> &kinetic)
    : kinetic(kinetic)
    , disc(kinetic.discretization())
  {
    kinetic_term(kinetic); // checks that there is one
  }

  template <int dim>
  MassOperator<dim>::~MassOperator() = default;

  template <int dim>
  void
  MassOperator<dim>::use_matrix_free()
  {
    const auto inertia = kinetic_term(kinetic);
    if (disc.is_simplex() || !disc.quadrature.is_tensor_product())
      throw std::invalid_argument(
        "MassOperator: matrix-free needs hexahedra and a tensor quadrature");
    if (inertia->is_lumped())
      throw std::invalid_argument(
        "MassOperator: matrix-free applies the consistent mass only");
    auto mf           = std::make_unique<MatrixFreeData>(disc);
    mf->degree        = disc.fe.degree;
    const auto q_1d   = disc.quadrature.get_tensor_basis()[0];
    mf->n_q_points_1d = q_1d.size();

    const unsigned int n_batches = mf->data.n_cell_batches();
    mf->density.assign(n_batches, VA(0.0));
    for (unsigned int batch = 0; batch < n_batches; ++batch)
      for (unsigned int lane = 0;
           lane < mf->data.n_active_entries_per_cell_batch(batch);
           ++lane)
        mf->density[batch][lane] =
          inertia->density(mf->data.get_cell_iterator(batch, lane)->material_id());

    mf->data.initialize_dof_vector(mf->diagonal);
    matrix_free_diagonal<dim>(mf->data, 0, mf->degree, mf->n_q_points_1d,
                              mf->diagonal,
                              [&](auto &phi) { mf->integrate_mass(phi); });
    const auto &constrained = mf->data.get_constrained_dofs();
    std::vector<bool> is_constrained(mf->diagonal.locally_owned_size(), false);
    for (const unsigned int i : constrained)
      is_constrained[i] = true;
    double largest = 0.0;
    for (unsigned int i = 0; i < mf->diagonal.locally_owned_size(); ++i)
      if (!is_constrained[i])
        largest = std::max(largest, mf->diagonal.local_element(i));
    largest = dealii::Utilities::MPI::max(largest, disc.communicator());
    mf->constrained_diagonal = largest > 0.0 ? largest : 1.0;
    for (const unsigned int i : constrained)
      mf->diagonal.local_element(i) = mf->constrained_diagonal;
    matrix_free = std::move(mf);
  }

  template <int dim>
  void
  MassOperator<dim>::apply(LevelVector &dst, const LevelVector &src) const
  {
    const MatrixFreeData &mf = *matrix_free;
    matrix_free_product<dim>(mf.data, 0, mf.degree, mf.n_q_points_1d, dst, src,
                             [&](auto &phi) { mf.integrate_mass(phi); });
    for (const unsigned int i : mf.data.get_constrained_dofs())
      dst.local_element(i) = mf.constrained_diagonal * src.local_element(i);
  }

  template <int dim>
  void
  MassOperator<dim>::vmult(VectorType &Mv, const VectorType &v) const
  {
    if (!matrix_free)
      {
        matrix().vmult(Mv, v);
        return;
      }
    LevelVector in, out;
    matrix_free->data.initialize_dof_vector(in);
    matrix_free->data.initialize_dof_vector(out);
    copy_owned(in, v);
    apply(out, in);
    copy_owned(Mv, out);
  }

  template <int dim>
  double
  MassOperator<dim>::scale() const
  {
    return matrix_free ? matrix_free->constrained_diagonal :
                         matrix().linfty_norm();
  }

  template <int dim>
  const MatrixType &
  MassOperator<dim>::matrix() const
  {
    if (!assembled)
      {
        auto m = std::make_unique<MatrixType>();
        disc.reinit_matrix(*m);
        VectorType zero, unused_gradient;
        disc.reinit_vector(zero);
        disc.reinit_vector(unused_gradient);
        kinetic.evaluate(zero, EvaluationLevel::hessian, &unused_gradient,
                         m.get());
        assembled = std::move(m);
      }
    return *assembled;
  }

  template <int dim>
  void
  MassOperator<dim>::solve(VectorType &a, const VectorType &f) const
  {
    a = 0.0;
    const double norm = f.l2_norm();
    if (!(norm > 0.0))
      return;
    dealii::SolverControl control(1000, 1e-13 * norm);
    if (!matrix_free)
      {
        dealii::TrilinosWrappers::SolverCG           cg(control);
        dealii::TrilinosWrappers::PreconditionJacobi jacobi;
        jacobi.initialize(matrix());
        cg.solve(matrix(), a, f, jacobi);
      }
    else
      {
        struct Product
        {
          const MassOperator &mass;
          void
          vmult(LevelVector &dst, const LevelVector &src) const
          {
            mass.apply(dst, src);
          }
        } product{*this};
        LevelVector rhs, solution;
        matrix_free->data.initialize_dof_vector(rhs);
        matrix_free->data.initialize_dof_vector(solution);
        copy_owned(rhs, f);
        for (const unsigned int i : matrix_free->data.get_constrained_dofs())
          rhs.local_element(i) = 0.0;
        dealii::DiagonalMatrix<LevelVector> jacobi;
        jacobi.get_vector() = matrix_free->diagonal;
        for (auto &d : jacobi.get_vector())
          d = 1.0 / d;
        dealii::SolverCG<LevelVector> cg(control);
        cg.solve(product, solution, rhs, jacobi);
        copy_owned(a, solution);
      }
  }

  template class MassOperator<2>;
  template class MassOperator<3>;
} // namespace vbe
