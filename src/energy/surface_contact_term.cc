#include <vbe/energy/continuous_collision.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/material/tangent_projection.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <array>
#include <functional>
#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // The length kappa = auto divides by: the mean sqrt(area) of the
    // triangles (2D: the mean segment length), as for the obstacles.
    template <int dim>
    double
    mean_face_size(const ContactSurface<dim> &surface)
    {
      double sum = 0.0;
      for (const auto &f : surface.faces)
        {
          const auto &a = surface.vertices[f[0]].X, &b = surface.vertices[f[1]].X;
          if constexpr (dim == 3)
            sum += std::sqrt(0.5 * dealii::cross_product_3d(
                                     b - a, surface.vertices[f[2]].X - a)
                                     .norm());
          else
            sum += (b - a).norm();
        }
      return sum / std::max<double>(surface.faces.size(), 1);
    }

    // The vertices of each candidate pair, in the order of pair_barrier:
    // f(vertices, how many, whether it is an edge-edge pair).
    template <int dim>
    void
    for_each_pair(const ContactSurface<dim> &s,
                  const ContactCandidates   &c,
                  const std::function<void(const unsigned int *, unsigned int,
                                           bool)>                  &f)
    {
      for (const auto &[p, face] : c.vertex_face)
        {
          unsigned int v[4] = {p, s.faces[face][0], s.faces[face][1], 0};
          if constexpr (dim == 3)
            v[3] = s.faces[face][2];
          f(v, dim + 1, false);
        }
      for (const auto &[a, b] : c.edge_edge)
        {
          const unsigned int v[4] = {s.edges[a][0], s.edges[a][1],
                                     s.edges[b][0], s.edges[b][1]};
          f(v, 4, true);
        }
    }
  } // namespace

  template <int dim>
  SurfaceContactTerm<dim>::SurfaceContactTerm(
    const Discretization<dim> &disc_,
    const ContactParameters   &parameters,
    const double               stiffest_modulus,
    const bool                 self_contact_)
    : disc(disc_)
    , contact_surface(extract_contact_surface(disc_, parameters.boundary_ids))
    , weights(surface_weights(contact_surface))
    , d_hat(vbe::barrier_distance(parameters, disc_.body_size()))
    , self_contact(self_contact_)
  {
    kappa.emplace(parameters, stiffest_modulus, mean_face_size(contact_surface));
  }

  template <int dim>
  dealii::types::global_dof_index
  SurfaceContactTerm<dim>::assembled(const dealii::types::global_dof_index dof,
                                     const bool column) const
  {
    const bool kept = !disc.homogeneous_constraints.is_constrained(dof) &&
                      (column || disc.owned_dofs.is_element(dof));
    return kept ? dof : dealii::numbers::invalid_dof_index;
  }

  template <int dim>
  std::vector<dealii::Tensor<1, dim>>
  SurfaceContactTerm<dim>::gather(const VectorType &v) const
  {
    const auto         &vertices = contact_surface.vertices;
    std::vector<double> values(vertices.size() * dim, 0.0);
    for (std::size_t k = 0; k < vertices.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        if (disc.owned_dofs.is_element(vertices[k].dofs[d]))
          values[k * dim + d] = v[vertices[k].dofs[d]];
    dealii::Utilities::MPI::sum(values, disc.communicator(), values);
    std::vector<dealii::Tensor<1, dim>> out(vertices.size());
    for (std::size_t k = 0; k < vertices.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        out[k][d] = values[k * dim + d];
    return out;
  }

  template <int dim>
  std::vector<dealii::Point<dim>>
  SurfaceContactTerm<dim>::positions(const VectorType &u) const
  {
    const auto                      values = gather(u);
    std::vector<dealii::Point<dim>> x(values.size());
    for (std::size_t k = 0; k < x.size(); ++k)
      x[k] = contact_surface.vertices[k].X + values[k];
    return x;
  }

  template <int dim>
  GlobalContribution
  SurfaceContactTerm<dim>::evaluate(const VectorType       &u,
                                    const EvaluationLevel   level,
                                    const HessianProjection projection) const
  {
    const auto x = positions(u);
    GlobalContribution result;
    if (!reached_without_crossing(x))
      {
        result.feasible = false;
        return result;
      }
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, d_hat, self_contact);
    const bool with_hessian = level == EvaluationLevel::hessian;
    const auto barrier = evaluate_pair_barrier(contact_surface, weights,
                                               candidates, x, d_hat,
                                               kappa->value(), with_hessian);
    result.value     = barrier.value;
    result.magnitude = std::abs(barrier.value);
    result.feasible  = barrier.feasible;
    if (level == EvaluationLevel::value || !barrier.feasible)
      return result;
    const auto &vertices = contact_surface.vertices;
    for (std::size_t k = 0; k < vertices.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        if (barrier.gradient[k][d] != 0.0)
          if (const auto dof = assembled(vertices[k].dofs[d], false);
              dof != dealii::numbers::invalid_dof_index)
            result.gradient.emplace_back(dof, barrier.gradient[k][d]);
    if (!with_hessian)
      return result;
    constexpr unsigned int n = PairBarrier<dim>::n_coordinates;
    for (const auto &block : barrier.hessian)
      {
        GlobalContribution::Block out;
        out.rows.resize(n);
        out.columns.resize(n);
        bool any_row = false;
        for (unsigned int i = 0; i < n; ++i)
          {
            const auto dof = vertices[block.vertices[i / dim]].dofs[i % dim];
            out.rows[i]    = assembled(dof, false);
            out.columns[i] = assembled(dof, true);
            any_row = any_row || out.rows[i] != dealii::numbers::invalid_dof_index;
          }
        if (!any_row)
          continue;
        out.values.reinit(n, n);
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < n; ++j)
            out.values(i, j) = block.hessian[i][j];
        if (projection != HessianProjection::none)
          project_matrix_to_psd(out.values);
        result.hessian.push_back(std::move(out));
      }
    return result;
  }

  template <int dim>
  double
  SurfaceContactTerm<dim>::min_distance(const VectorType &u) const
  {
    const auto x = positions(u);
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, d_hat, self_contact);
    return evaluate_pair_barrier(contact_surface, weights, candidates, x, d_hat,
                                 kappa->value(), false)
      .min_distance;
  }

  template <int dim>
  std::vector<typename SurfaceContactTerm<dim>::Coupling>
  SurfaceContactTerm<dim>::couplings(const VectorType &u) const
  {
    const auto x = positions(u);
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, 2 * d_hat, self_contact);
    const auto           &vertices = contact_surface.vertices;
    std::vector<Coupling> entries;
    constexpr auto        invalid = dealii::numbers::invalid_dof_index;
    for_each_pair<dim>(contact_surface, candidates,
                       [&](const unsigned int *v, const unsigned int n, bool) {
                         for (unsigned int a = 0; a < n * dim; ++a)
                           {
                             const auto row =
                               assembled(vertices[v[a / dim]].dofs[a % dim], false);
                             if (row == invalid)
                               continue;
                             for (unsigned int b = 0; b < n * dim; ++b)
                               {
                                 const auto column = assembled(
                                   vertices[v[b / dim]].dofs[b % dim], true);
                                 if (column != invalid)
                                   entries.emplace_back(row, column);
                               }
                           }
                       });
    std::sort(entries.begin(), entries.end());
    entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
    return entries;
  }

  template <int dim>
  bool
  SurfaceContactTerm<dim>::admits_guess(const VectorType &start,
                                        const VectorType &guess) const
  {
    VectorType dx(guess);
    dx -= start;
    return !(max_feasible_step(start, dx, 1.0) <= 1.0);
  }

  template <int dim>
  double
  SurfaceContactTerm<dim>::time_of_impact(
    const std::vector<dealii::Point<dim>> &x0,
    const std::vector<dealii::Point<dim>> &x1) const
  {
    const auto candidates =
      find_contact_candidates(contact_surface, x0, x1, 0.0, self_contact);
    double t = std::numeric_limits<double>::infinity();
    for_each_pair<dim>(
      contact_surface, candidates,
      [&](const unsigned int *v, unsigned int, const bool edge_edge) {
        if constexpr (dim == 3)
          {
            std::array<dealii::Tensor<1, 3>, 4> y, dy;
            for (unsigned int k = 0; k < 4; ++k)
              y[k] = x0[v[k]], dy[k] = x1[v[k]] - x0[v[k]];
            t = std::min(t, edge_edge ? edge_edge_time_of_impact(y, dy) :
                                        point_triangle_time_of_impact(y, dy));
          }
        else
          {
            std::array<dealii::Tensor<1, 2>, 3> y, dy;
            for (unsigned int k = 0; k < 3; ++k)
              y[k] = x0[v[k]], dy[k] = x1[v[k]] - x0[v[k]];
            t = std::min(t, point_edge_time_of_impact<2>(y, dy));
          }
      });
    return t;
  }

  template <int dim>
  double
  SurfaceContactTerm<dim>::max_feasible_step(const VectorType &u,
                                             const VectorType &dx,
                                             const double      limit) const
  {
    const double length = std::isfinite(limit) ? limit : 1.0;
    const auto   x0     = positions(u);
    const auto   step   = gather(dx);
    std::vector<dealii::Point<dim>> x1(x0.size());
    for (std::size_t k = 0; k < x0.size(); ++k)
      x1[k] = x0[k] + length * step[k];
    const double t = time_of_impact(x0, x1);
    if (!std::isfinite(t))
      return std::isfinite(limit) ? t : length;
    return t * length;
  }

  template <int dim>
  void
  SurfaceContactTerm<dim>::guard_evaluations(const VectorType &u_safe)
  {
    safe_positions = positions(u_safe);
    guarded        = true;
  }

  template <int dim>
  bool
  SurfaceContactTerm<dim>::reached_without_crossing(
    const std::vector<dealii::Point<dim>> &x) const
  {
    if (!guarded)
      return true;
    if (!(time_of_impact(safe_positions, x) <= 1.0))
      {
        safe_positions = x;
        return true;
      }
    return false;
  }

  template class SurfaceContactTerm<2>;
  template class SurfaceContactTerm<3>;
} // namespace vbe
