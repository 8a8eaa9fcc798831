#include <vbe/energy/elastic_term.h>
#include <vbe/energy/feasible_step.h>
#include <vbe/material/tangent_projection.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace vbe
{
  template <int dim>
  ElasticTerm<dim>::ElasticTerm(
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
      materials_)
    : materials(std::move(materials_))
  {
    const Tensor<2, dim> identity = dealii::unit_symmetric_tensor<dim>();
    for (const auto &[id, model] : materials)
      {
        const Tensor<4, dim> A = model->tangent(identity);
        double               norm2 = 0;
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            norm2 += scalar_product(A[i][j], A[i][j]);
        modulus[id] = std::sqrt(norm2);
      }
  }

  template <int dim>
  bool
  ElasticTerm<dim>::restricts_steps() const
  {
    for (const auto &[id, model] : materials)
      if (!model->defined_for_inverted())
        return true;
    return false;
  }

  template <int dim>
  double
  ElasticTerm<dim>::max_feasible_step(
    const CellData<dim>                       &cell,
    const std::vector<dealii::Tensor<2, dim>> &dF,
    const double                               limit) const
  {
    double step = std::numeric_limits<double>::infinity();
    if (material(cell.cell->material_id()).defined_for_inverted())
      return step;
    for (unsigned int q = 0; q < dF.size(); ++q)
      step = std::min(step,
                      step_to_zero_jacobian_below((*cell.F)[q], dF[q], limit));
    return step;
  }

  template <int dim>
  const Material<dim> &
  ElasticTerm<dim>::material(const dealii::types::material_id id) const
  {
    const auto it = materials.find(id);
    if (it == materials.end())
      throw std::invalid_argument("no material for material id " +
                                  std::to_string(id));
    return *it->second;
  }

  namespace
  {
    // The upper triangle of one quadrature point's A : grad N_i x grad N_j
    // added to K. w[i][k] = grad N_i . A[c_i][.][k][.] is the row of dof i
    // against component k, so that K_ij = w[i][c_j] . grad N_j (dim^2 less
    // work than the full contraction per pair).
    template <int dim>
    void
    add_tangent_at_point(const dealii::FEValues<dim>                  &fe_values,
                         const std::vector<unsigned int>              &component,
                         const Tensor<4, dim>                         &A,
                         const unsigned int                            q,
                         const double                                  JxW,
                         std::vector<std::array<Tensor<1, dim>, dim>> &w,
                         dealii::FullMatrix<double>                   &K)
    {
      const unsigned int n_dofs = fe_values.dofs_per_cell;
      for (unsigned int i = 0; i < n_dofs; ++i)
        {
          const Tensor<1, dim> grad_N = fe_values.shape_grad(i, q) * JxW;
          const unsigned int   c      = component[i];
          for (unsigned int k = 0; k < dim; ++k)
            {
              Tensor<1, dim> row;
              for (unsigned int J = 0; J < dim; ++J)
                for (unsigned int L = 0; L < dim; ++L)
                  row[L] += grad_N[J] * A[c][J][k][L];
              w[i][k] = row;
            }
        }
      // K is symmetric (a Hessian): the upper triangle, mirrored later.
      for (unsigned int i = 0; i < n_dofs; ++i)
        for (unsigned int j = i; j < n_dofs; ++j)
          K(i, j) += w[i][component[j]] * fe_values.shape_grad(j, q);
    }

    // Where the tangent has the compact form A = a I (x) I + b G [x] G^T +
    // c G (x) G (CompactTangent), the dim x dim block of scalar shapes s, r
    // is the sum over the quadrature points of a (grad N_s . grad N_r) I +
    // b h_r (x) h_s + c h_s (x) h_r with h = G grad N: about a third of the
    // arithmetic of the general contraction. The points' vectors are kept,
    // then each block is summed over them in registers and added to the
    // upper triangle of K.
    template <int dim>
    class CompactCellTangent
    {
    public:
      // Whether the cell's element is one scalar element per component
      // (FESystem(FE_Q or FE_SimplexP, dim)), which this kernel assumes.
      static bool
      applies(const dealii::FiniteElement<dim> &fe)
      {
        return fe.n_base_elements() == 1 && fe.element_multiplicity(0) == dim &&
               fe.is_primitive();
      }

      // Sized for @p fe and @p n_points; the storage of an earlier cell is
      // reused (every entry is overwritten by add_point()).
      void
      reinit(const dealii::FiniteElement<dim> &fe, const unsigned int points)
      {
        n_shapes = fe.base_element(0).n_dofs_per_cell();
        n_points = points;
        dof_of.resize(n_shapes * dim);
        for (auto *v : {&grad, &h, &hb, &hc})
          v->resize(n_shapes * n_points);
        aw.resize(n_points);
        for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
          {
            const auto [component, shape] = fe.system_to_component_index(i);
            dof_of[shape * dim + component] = i;
          }
      }

      void
      add_point(const dealii::FEValues<dim> &fe_values,
                const CompactTangent<dim>   &t,
                const unsigned int           q,
                const double                 JxW)
      {
        aw[q] = t.a * JxW;
        for (unsigned int s = 0, k = q * n_shapes; s < n_shapes; ++s, ++k)
          {
            grad[k] = fe_values.shape_grad(dof_of[s * dim], q);
            h[k]    = t.G * grad[k];
            hb[k]   = (t.b * JxW) * h[k];
            hc[k]   = (t.c * JxW) * h[k];
          }
      }

      // Adds the blocks to the upper triangle of K.
      void
      add_to(dealii::FullMatrix<double> &K) const
      {
        for (unsigned int s = 0; s < n_shapes; ++s)
          for (unsigned int r = s; r < n_shapes; ++r)
            {
              double B[dim][dim] = {};
              for (unsigned int q = 0; q < n_points; ++q)
                {
                  const unsigned int qs = q * n_shapes + s, qr = q * n_shapes + r;
                  const double       d  = aw[q] * (grad[qs] * grad[qr]);
                  for (unsigned int i = 0; i < dim; ++i)
                    {
                      for (unsigned int k = 0; k < dim; ++k)
                        B[i][k] += hb[qr][i] * h[qs][k] + hc[qs][i] * h[qr][k];
                      B[i][i] += d;
                    }
                }
              for (unsigned int i = 0; i < dim; ++i)
                // The block of s with itself is symmetric: its upper half.
                for (unsigned int k = (r == s ? i : 0); k < dim; ++k)
                  {
                    const unsigned int row = dof_of[s * dim + i];
                    const unsigned int col = dof_of[r * dim + k];
                    K(std::min(row, col), std::max(row, col)) += B[i][k];
                  }
            }
      }

    private:
      unsigned int                n_shapes = 0, n_points = 0;
      std::vector<unsigned int>   dof_of; // [shape * dim + component]
      std::vector<Tensor<1, dim>> grad, h, hb, hc; // [point * n_shapes + shape]
      std::vector<double>         aw;
    };

    // P and the tangent dP/dF at F, projected where @p projection asks.
    template <int dim>
    void
    point_tangent(const Material<dim>    &model,
                  const Tensor<2, dim>   &F,
                  const HessianProjection projection,
                  Tensor<2, dim>         &P,
                  Tensor<4, dim>         &A)
    {
      model.stress_and_tangent(F, P, A);
      if (projection == HessianProjection::quadrature_point)
        A = model.has_analytic_projected_tangent() ? model.projected_tangent(F) :
                                                     project_tangent_to_psd(A);
    }

    // K's lower triangle from its upper one; with element projection K is
    // the elastic matrix alone, projected and then added to @p hessian.
    // Every term's Hessian is symmetric, so what K held before this term
    // is too, and the lower triangle is the mirror of the upper one.
    void
    complete_cell_matrix(dealii::FullMatrix<double> &K,
                         const bool                  project_element,
                         dealii::FullMatrix<double> &hessian)
    {
      for (unsigned int i = 0; i < K.m(); ++i)
        for (unsigned int j = i + 1; j < K.n(); ++j)
          K(j, i) = K(i, j);
      if (project_element)
        {
          project_matrix_to_psd(K);
          hessian.add(1.0, K);
        }
    }
  } // namespace

  template <int dim>
  void
  ElasticTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                          const EvaluationLevel level,
                                          CellContribution     &out) const
  {
    const auto          &fe_values = *cell.fe_values;
    const auto          &component = *cell.dof_component;
    const Material<dim> &model     = material(cell.cell->material_id());
    const unsigned int   n_dofs    = fe_values.dofs_per_cell;
    const double         stiffness = modulus.at(cell.cell->material_id());

    Tensor<2, dim> P;
    Tensor<4, dim> A;
    const bool     compact =
      level == EvaluationLevel::hessian &&
      cell.projection != HessianProjection::quadrature_point &&
      model.has_compact_tangent() &&
      CompactCellTangent<dim>::applies(fe_values.get_fe());
    // Per-thread storage, so that a cell allocates nothing.
    static thread_local CompactCellTangent<dim> compact_tangent;
    if (compact)
      compact_tangent.reinit(fe_values.get_fe(), fe_values.n_quadrature_points);
    // Rows of the tangent per dof and component (add_tangent_at_point).
    std::vector<std::array<Tensor<1, dim>, dim>> w(
      level == EvaluationLevel::hessian && !compact ? n_dofs : 0);
    // Element projection needs the elastic part of the cell matrix alone.
    const bool project_element = level == EvaluationLevel::hessian &&
                                 cell.projection == HessianProjection::element;
    dealii::FullMatrix<double> elastic_matrix(project_element ? n_dofs : 0,
                                              project_element ? n_dofs : 0);
    dealii::FullMatrix<double> &K = project_element ? elastic_matrix : out.hessian;

    for (const unsigned int q : fe_values.quadrature_point_indices())
      {
        const Tensor<2, dim> &F   = (*cell.F)[q];
        const double          JxW = fe_values.JxW(q);
        if (!model.defined_for_inverted() && !(determinant(F) > 0.0))
          {
            out.feasible = false;
            return;
          }
        const double psi = model.energy_density(F);
        if (!std::isfinite(psi))
          {
            out.feasible = false;
            return;
          }
        out.value += psi * JxW;
        out.magnitude += stiffness * scalar_product(F, F) * JxW;
        if (level == EvaluationLevel::value)
          continue;

        if (compact)
          {
            P = model.first_piola_stress(F);
            compact_tangent.add_point(fe_values, model.compact_tangent(F), q,
                                       JxW);
          }
        else if (level == EvaluationLevel::hessian)
          point_tangent(model, F, cell.projection, P, A);
        else
          P = model.first_piola_stress(F);

        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const Tensor<1, dim> &grad_N = fe_values.shape_grad(i, q);
            out.gradient(i) += (P[component[i]] * grad_N) * JxW;
          }
        if (level == EvaluationLevel::hessian && !compact)
          add_tangent_at_point<dim>(fe_values, component, A, q, JxW, w, K);
      }
    if (compact)
      compact_tangent.add_to(K);
    if (level == EvaluationLevel::hessian)
      complete_cell_matrix(K, project_element, out.hessian);
  }

  template class ElasticTerm<2>;
  template class ElasticTerm<3>;
} // namespace vbe
