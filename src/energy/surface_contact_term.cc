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
    add_rows(barrier.gradient, barrier.hessian,
             projection != HessianProjection::none, result);
    return result;
  }

  template <int dim>
  void
  SurfaceContactTerm<dim>::add_rows(
    const std::vector<dealii::Tensor<1, dim>>           &gradient,
    const std::vector<typename PairBarrier<dim>::Block> &blocks,
    const bool                                           project,
    GlobalContribution                                  &result) const
  {
    const auto &vertices = contact_surface.vertices;
    for (std::size_t k = 0; k < vertices.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        if (gradient[k][d] != 0.0)
          if (const auto dof = assembled(vertices[k].dofs[d], false);
              dof != dealii::numbers::invalid_dof_index)
            result.gradient.emplace_back(dof, gradient[k][d]);
    constexpr unsigned int n = PairBarrier<dim>::n_coordinates;
    for (const auto &block : blocks)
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
        if (project)
          project_matrix_to_psd(out.values);
        result.hessian.push_back(std::move(out));
      }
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
  std::vector<dealii::Tensor<1, dim>>
  SurfaceContactTerm<dim>::body_forces(const VectorType &u) const
  {
    const auto x = positions(u);
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, d_hat, self_contact);
    const auto barrier = evaluate_pair_barrier(contact_surface, weights,
                                               candidates, x, d_hat,
                                               kappa->value(), false);
    std::vector<dealii::Tensor<1, dim>> forces(contact_surface.n_bodies);
    for (std::size_t k = 0; k < x.size(); ++k)
      forces[contact_surface.body[k]] -= barrier.gradient[k];
    return forces;
  }

  template <int dim>
  std::vector<PairGradient<dim>>
  SurfaceContactTerm<dim>::pair_gradients(const VectorType &u) const
  {
    const auto x = positions(u);
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, d_hat, self_contact);
    return evaluate_pair_barrier(contact_surface, weights, candidates, x,
                                 d_hat, kappa->value(), false, true)
      .pairs;
  }

  template <int dim>
  std::vector<typename SurfaceContactTerm<dim>::Coupling>
  SurfaceContactTerm<dim>::couplings(const VectorType &u) const
  {
    const auto x = positions(u);
    const auto candidates =
      find_contact_candidates(contact_surface, x, x, 2 * d_hat, self_contact);
    constexpr unsigned int n = PairBarrier<dim>::n_vertices;
    std::vector<std::array<unsigned int, n>> sets;
    for_each_pair<dim>(contact_surface, candidates,
                       [&](const unsigned int *v, unsigned int, bool) {
                         std::array<unsigned int, n> set;
                         std::copy(v, v + n, set.begin());
                         sets.push_back(set);
                       });
    return couplings_of(sets);
  }

  namespace
  {
    using Index = dealii::types::global_dof_index;

    // Compressed rows: the values of row k are values[start[k], start[k+1]).
    template <typename T>
    struct CompressedRows
    {
      std::vector<std::size_t> start;
      std::vector<T>           values;
    };

    // The vertices b that share a set with each row vertex a (with
    // repeats), grouped by a with counting.
    template <std::size_t n>
    CompressedRows<unsigned int>
    partners_of(const std::vector<std::array<unsigned int, n>> &sets,
                const std::vector<bool>                        &has_row)
    {
      const std::size_t            n_vertices = has_row.size();
      CompressedRows<unsigned int> p;
      p.start.assign(n_vertices + 1, 0);
      for (const auto &v : sets)
        for (const unsigned int a : v)
          if (has_row[a])
            p.start[a + 1] += n;
      for (std::size_t k = 0; k < n_vertices; ++k)
        p.start[k + 1] += p.start[k];
      p.values.resize(p.start[n_vertices]);
      std::vector<std::size_t> next(p.start.begin(), p.start.end() - 1);
      for (const auto &v : sets)
        for (const unsigned int a : v)
          if (has_row[a])
            for (const unsigned int b : v)
              p.values[next[a]++] = b;
      return p;
    }

    // Each row vertex's assembled columns (dim per partner vertex),
    // sorted and unique.
    template <int dim>
    CompressedRows<Index>
    columns_of(CompressedRows<unsigned int> &partners,
               const std::vector<Index>     &columns)
    {
      const std::size_t     n_vertices = partners.start.size() - 1;
      CompressedRows<Index> c;
      c.start.assign(n_vertices + 1, 0);
      c.values.reserve(partners.values.size());
      for (std::size_t a = 0; a < n_vertices; ++a)
        {
          const auto first = partners.values.begin() + partners.start[a];
          const auto last  = partners.values.begin() + partners.start[a + 1];
          std::sort(first, last);
          const auto end       = std::unique(first, last);
          const auto own_start = c.values.size();
          for (auto b = first; b != end; ++b)
            for (unsigned int d = 0; d < dim; ++d)
              if (columns[*b * dim + d] != dealii::numbers::invalid_dof_index)
                c.values.push_back(columns[*b * dim + d]);
          std::sort(c.values.begin() + own_start, c.values.end());
          c.values.erase(std::unique(c.values.begin() + own_start,
                                     c.values.end()),
                         c.values.end());
          c.start[a + 1] = c.values.size();
        }
      return c;
    }

    // The rows in increasing order, each with its vertex's columns; a dof
    // that two vertices share (not in a surface made of distinct mesh
    // vertices) gets the union of both.
    template <int dim>
    std::vector<std::pair<Index, Index>>
    entries_by_row(const std::vector<Index>    &rows,
                   const CompressedRows<Index> &columns)
    {
      const std::size_t                         n_vertices = columns.start.size() - 1;
      std::vector<std::pair<Index, unsigned int>> row_vertex;
      for (std::size_t a = 0; a < n_vertices; ++a)
        if (columns.start[a + 1] > columns.start[a])
          for (unsigned int d = 0; d < dim; ++d)
            if (rows[a * dim + d] != dealii::numbers::invalid_dof_index)
              row_vertex.emplace_back(rows[a * dim + d], a);
      std::sort(row_vertex.begin(), row_vertex.end());
      std::size_t n_entries = 0;
      for (const auto &[row, a] : row_vertex)
        n_entries += columns.start[a + 1] - columns.start[a];
      std::vector<std::pair<Index, Index>> entries;
      entries.reserve(n_entries);
      std::vector<Index> merged;
      for (std::size_t i = 0; i < row_vertex.size();)
        {
          const Index row = row_vertex[i].first;
          std::size_t j   = i + 1;
          while (j < row_vertex.size() && row_vertex[j].first == row)
            ++j;
          merged.clear();
          for (std::size_t k = i; k < j; ++k)
            {
              const unsigned int a = row_vertex[k].second;
              merged.insert(merged.end(),
                            columns.values.begin() + columns.start[a],
                            columns.values.begin() + columns.start[a + 1]);
            }
          if (j > i + 1) // already sorted and unique for one vertex
            {
              std::sort(merged.begin(), merged.end());
              merged.erase(std::unique(merged.begin(), merged.end()),
                           merged.end());
            }
          for (const auto c : merged)
            entries.emplace_back(row, c);
          i = j;
        }
      return entries;
    }
  } // namespace

  // The distinct vertex pairs (a, b) of the sets first (16 per 3D set,
  // grouped by a with counting), then each row vertex's columns once:
  // assembled() once per vertex dof, not 144 times per set, and no sort of
  // every set's entries.
  template <int dim>
  std::vector<typename SurfaceContactTerm<dim>::Coupling>
  SurfaceContactTerm<dim>::couplings_of(
    const std::vector<std::array<unsigned int, PairBarrier<dim>::n_vertices>>
      &sets) const
  {
    const auto       &vertices   = contact_surface.vertices;
    const std::size_t n_vertices = vertices.size();
    std::vector<Index> rows(n_vertices * dim), columns(n_vertices * dim);
    std::vector<bool>  has_row(n_vertices, false);
    for (std::size_t k = 0; k < n_vertices; ++k)
      for (unsigned int d = 0; d < dim; ++d)
        {
          rows[k * dim + d]    = assembled(vertices[k].dofs[d], false);
          columns[k * dim + d] = assembled(vertices[k].dofs[d], true);
          if (rows[k * dim + d] != dealii::numbers::invalid_dof_index)
            has_row[k] = true;
        }
    auto partners = partners_of(sets, has_row);
    return entries_by_row<dim>(rows, columns_of<dim>(partners, columns));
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
  SurfaceContactTerm<dim>::begin_step(const VectorType &u_n, double)
  {
    if (guarded)
      safe_positions = positions(u_n);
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
