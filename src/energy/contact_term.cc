#include <vbe/energy/contact_term.h>

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace vbe
{
  namespace
  {
    // The nodes of face @p f of @p cell into @p nodes (by base-element
    // index), each weighted by its shape function's integral over the face
    // (what a uniform pressure loads it with) where all are positive; P2
    // triangles give their vertices zero, so there the area is split
    // evenly. Returns the face's area.
    template <int dim, typename Cell, typename Node>
    double
    add_face_nodes(const Discretization<dim>    &disc,
                   const Cell                   &cell,
                   const unsigned int            f,
                   dealii::FEFaceValues<dim>    &face_values,
                   std::map<unsigned int, Node> &nodes)
    {
      const auto &fe          = disc.fe;
      const auto &unit_points = fe.get_unit_support_points();
      face_values.reinit(cell, f);
      double area = 0.0;
      for (const unsigned int q : face_values.quadrature_point_indices())
        area += face_values.JxW(q);
      std::vector<std::pair<unsigned int, double>> on_face;
      bool                                         positive = true;
      for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
        if (fe.has_support_on_face(i, f))
          {
            const auto [component, base] = fe.system_to_component_index(i);
            Node &node                   = nodes[base];
            node.local_dofs[component]   = i;
            if (component == 0)
              {
                node.X = disc.mapping.transform_unit_to_real_cell(
                  cell, unit_points[i]);
                double integral = 0.0;
                for (const unsigned int q :
                     face_values.quadrature_point_indices())
                  integral +=
                    face_values.shape_value(i, q) * face_values.JxW(q);
                positive = positive && integral > 1e-12 * area;
                on_face.emplace_back(base, integral);
              }
          }
      for (const auto &[base, integral] : on_face)
        nodes[base].weight += positive ? integral : area / on_face.size();
      return area;
    }
  } // namespace

  template <int dim>
  ContactTerm<dim>::ContactTerm(const Discretization<dim> &discretization,
                                const ContactParameters   &parameters_,
                                const double               body_stiffness)
    : disc(discretization)
    , parameters(parameters_)
    , d_hat(vbe::barrier_distance(parameters_, discretization.body_size()))
    , cell_nodes(discretization.triangulation.n_active_cells())
  {
    kappa_state.emplace(parameters, body_stiffness, collect_surface_nodes());

    for (const auto &o : parameters.obstacles)
      {
        const bool plane = o.kind == ContactParameters::Obstacle::Kind::plane;
        auto       f = std::make_unique<dealii::FunctionParser<dim>>(plane ? 1 : dim);
        f->initialize(dim == 2 ? "x,y,t" : "x,y,z,t", o.expressions,
                      {{"pi", M_PI}}, true);
        positions.push_back(std::move(f));
      }
    centre.resize(parameters.obstacles.size());
    offset.resize(parameters.obstacles.size());
    set_time(0.0);
  }

  template <int dim>
  double
  ContactTerm<dim>::collect_surface_nodes()
  {
    dealii::FEFaceValues<dim> face_values(disc.mapping, disc.fe,
                                          disc.face_quadrature,
                                          dealii::update_values |
                                            dealii::update_JxW_values);
    const auto &ids       = parameters.boundary_ids;
    double      face_size = 0.0, n_faces = 0.0;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !cell->at_boundary())
          continue;
        std::map<unsigned int, Node> nodes; // by base-element index
        for (const unsigned int f : cell->face_indices())
          {
            const auto face = cell->face(f);
            if (!face->at_boundary() ||
                (!ids.empty() &&
                 std::find(ids.begin(), ids.end(), face->boundary_id()) ==
                   ids.end()))
              continue;
            const double area = add_face_nodes(disc, cell, f, face_values, nodes);
            face_size += dim == 3 ? std::sqrt(area) : area;
            n_faces += 1.0;
          }
        for (const auto &[base, node] : nodes)
          if (node.weight > 0)
            cell_nodes[cell->active_cell_index()].push_back(node);
      }
    const MPI_Comm comm = disc.communicator();
    face_size           = dealii::Utilities::MPI::sum(face_size, comm);
    n_faces             = dealii::Utilities::MPI::sum(n_faces, comm);
    return face_size / std::max(n_faces, 1.0);
  }

  template <int dim>
  void
  ContactTerm<dim>::set_time(const double time)
  {
    const dealii::Point<dim> origin;
    for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
      {
        positions[k]->set_time(time);
        if (parameters.obstacles[k].kind == ContactParameters::Obstacle::Kind::plane)
          offset[k] = positions[k]->value(origin, 0);
        else
          for (unsigned int d = 0; d < dim; ++d)
            centre[k][d] = positions[k]->value(origin, d);
      }
  }

  template <int dim>
  double
  ContactTerm<dim>::distance(const unsigned int        k,
                             const dealii::Point<dim> &x,
                             dealii::Tensor<1, dim>   &n,
                             dealii::Tensor<2, dim>   *hessian) const
  {
    const auto &o = parameters.obstacles[k];
    if (o.kind == ContactParameters::Obstacle::Kind::plane)
      {
        for (unsigned int d = 0; d < dim; ++d)
          n[d] = o.normal[d];
        if (hessian)
          *hessian = 0;
        return n * x - offset[k];
      }
    const dealii::Tensor<1, dim> p = x - dealii::Point<dim>(centre[k]);
    const double                 r = p.norm();
    n = r > 0 ? p / r : dealii::Tensor<1, dim>();
    if (hessian)
      *hessian = r > 0 ? (dealii::unit_symmetric_tensor<dim>() -
                          dealii::outer_product(n, n)) / r :
                         dealii::Tensor<2, dim>();
    return r - o.radius;
  }

  template <int dim>
  void
  ContactTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                          const EvaluationLevel level,
                                          CellContribution     &out) const
  {
    const auto &nodes = cell_nodes[cell.cell->active_cell_index()];
    const auto &u     = *cell.local_u;
    for (const Node &node : nodes)
      {
        const dealii::Point<dim> x = node.position(u);
        for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
          {
            dealii::Tensor<1, dim> n;
            dealii::Tensor<2, dim> d2;
            const double d = distance(k, x, n, level == EvaluationLevel::hessian ?
                                                 &d2 : nullptr);
            if (!(d > 0))
              {
                out.feasible = false;
                return;
              }
            if (d >= d_hat)
              continue;
            const auto   b = log_barrier(d, d_hat);
            const double s = stiffness() * node.weight;
            out.value += s * b[0];
            out.magnitude += std::abs(s * b[0]);
            if (level == EvaluationLevel::value)
              continue;
            for (unsigned int c = 0; c < dim; ++c)
              out.gradient(node.local_dofs[c]) += s * b[1] * n[c];
            if (level != EvaluationLevel::hessian)
              continue;
            // b' < 0 makes b' grad^2 d (a sphere's curvature) negative:
            // dropped when the Hessian must be positive semi-definite.
            const bool keep_curvature = cell.projection == HessianProjection::none;
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int c = 0; c < dim; ++c)
                out.hessian(node.local_dofs[a], node.local_dofs[c]) +=
                  s * (b[2] * n[a] * n[c] + (keep_curvature ? b[1] * d2[a][c] : 0.0));
          }
      }
  }

  template <int dim>
  double
  ContactTerm<dim>::max_feasible_step(const CellData<dim> &cell,
                                      const std::vector<dealii::Tensor<2, dim>> &,
                                      const double) const
  {
    double      step  = std::numeric_limits<double>::infinity();
    const auto &nodes = cell_nodes[cell.cell->active_cell_index()];
    if (nodes.empty() || !cell.local_dx)
      return step;
    const auto &u  = *cell.local_u;
    const auto &du = *cell.local_dx;
    for (const Node &node : nodes)
      {
        dealii::Point<dim>     x = node.X;
        dealii::Tensor<1, dim> q;
        for (unsigned int c = 0; c < dim; ++c)
          {
            x[c] += u(node.local_dofs[c]);
            q[c] = du(node.local_dofs[c]);
          }
        step = std::min(step, time_of_impact(x, q));
      }
    return step;
  }

  template <int dim>
  double
  ContactTerm<dim>::time_of_impact(const dealii::Point<dim>     &x,
                                   const dealii::Tensor<1, dim> &q) const
  {
    double step = std::numeric_limits<double>::infinity();
    for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
      {
        const auto &o = parameters.obstacles[k];
        if (o.kind == ContactParameters::Obstacle::Kind::plane)
          {
            dealii::Tensor<1, dim> n;
            const double           d    = distance(k, x, n, nullptr);
            const double           rate = n * q;
            if (rate < 0)
              step = std::min(step, std::max(d, 0.0) / -rate);
            continue;
          }
        // |p + s q| = r: the smaller root of a s^2 + 2 b s + c = 0.
        const dealii::Tensor<1, dim> p = x - dealii::Point<dim>(centre[k]);
        const double a = q * q, b = p * q, c = p * p - o.radius * o.radius;
        const double discriminant = b * b - a * c;
        if (b < 0 && discriminant >= 0)
          step = std::min(step, std::max(c, 0.0) / (-b + std::sqrt(discriminant)));
      }
    return step;
  }

  template <int dim>
  double
  ContactTerm<dim>::step_to_contact(const VectorType &from,
                                    const VectorType &to) const
  {
    VectorType start, end;
    disc.reinit_ghosted_vector(start);
    disc.reinit_ghosted_vector(end);
    start = from;
    end   = to;
    dealii::Vector<double> a(disc.fe.n_dofs_per_cell()), b(a);
    double                 step = std::numeric_limits<double>::infinity();
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = cell_nodes[cell->active_cell_index()];
        if (nodes.empty())
          continue;
        cell->get_dof_values(start, a);
        cell->get_dof_values(end, b);
        for (const Node &node : nodes)
          {
            dealii::Point<dim>     x = node.X;
            dealii::Tensor<1, dim> q;
            for (unsigned int c = 0; c < dim; ++c)
              {
                x[c] += a(node.local_dofs[c]);
                q[c] = b(node.local_dofs[c]) - a(node.local_dofs[c]);
              }
            step = std::min(step, time_of_impact(x, q));
          }
      }
    return dealii::Utilities::MPI::min(step, disc.communicator());
  }

  template <int dim>
  void
  ContactTerm<dim>::make_admissible(VectorType &x) const
  {
    if (!parameters.moving())
      return;
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = x;
    std::vector<dealii::types::global_dof_index> indices(disc.fe.n_dofs_per_cell());
    dealii::Vector<double>                       local(disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = cell_nodes[cell->active_cell_index()];
        if (nodes.empty())
          continue;
        cell->get_dof_indices(indices);
        cell->get_dof_values(ghosted, local);
        for (const Node &node : nodes)
          {
            dealii::Point<dim> position = node.position(local);
            for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
              {
                dealii::Tensor<1, dim> n;
                const double           d = distance(k, position, n, nullptr);
                if (d >= 0.25 * d_hat)
                  continue;
                position += (0.5 * d_hat - d) * n;
              }
            for (unsigned int c = 0; c < dim; ++c)
              {
                const auto i = indices[node.local_dofs[c]];
                if (disc.owned_dofs.is_element(i) &&
                    !disc.homogeneous_constraints.is_constrained(i))
                  x[i] = position[c] - node.X[c];
              }
          }
      }
    x.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  ContactMeasure
  ContactTerm<dim>::measure(const VectorType &u) const
  {
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u;
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    double min_distance = std::numeric_limits<double>::max();
    std::vector<dealii::Tensor<1, dim>> force(parameters.obstacles.size());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = cell_nodes[cell->active_cell_index()];
        if (nodes.empty())
          continue;
        cell->get_dof_values(ghosted, local);
        for (const Node &node : nodes)
          {
            const dealii::Point<dim> x = node.position(local);
            for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
              {
                dealii::Tensor<1, dim> n;
                const double           d = distance(k, x, n, nullptr);
                min_distance             = std::min(min_distance, d);
                if (d > 0 && d < d_hat)
                  force[k] -= stiffness() * node.weight *
                              log_barrier(d, d_hat)[1] * n;
              }
          }
      }
    const MPI_Comm comm = disc.communicator();
    ContactMeasure     m;
    unsigned long long n_nodes = 0;
    for (const auto &nodes : cell_nodes)
      n_nodes += nodes.size();
    m.n_nodes      = dealii::Utilities::MPI::sum(n_nodes, comm);
    m.min_distance = dealii::Utilities::MPI::min(min_distance, comm);
    for (auto &f : force)
      {
        for (unsigned int d = 0; d < dim; ++d)
          f[d] = dealii::Utilities::MPI::sum(f[d], comm);
        m.force += f.norm();
      }
    if (m.n_nodes == 0)
      m.min_distance = -1.0;
    return m;
  }

  template <int dim>
  std::vector<dealii::Tensor<1, dim>>
  ContactTerm<dim>::body_forces(const VectorType                &u,
                                const std::vector<unsigned int> &body_of_cell,
                                const unsigned int               n_bodies) const
  {
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u;
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    std::vector<double>    force(n_bodies * dim, 0.0);
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = cell_nodes[cell->active_cell_index()];
        if (nodes.empty())
          continue;
        cell->get_dof_values(ghosted, local);
        const unsigned int body = body_of_cell[cell->active_cell_index()];
        for (const Node &node : nodes)
          for (unsigned int k = 0; k < parameters.obstacles.size(); ++k)
            {
              dealii::Tensor<1, dim> n;
              const double d = distance(k, node.position(local), n, nullptr);
              const double f = normal_force(d, node.weight);
              for (unsigned int c = 0; c < dim; ++c)
                force[body * dim + c] += f * n[c];
            }
      }
    dealii::Utilities::MPI::sum(force, disc.communicator(), force);
    std::vector<dealii::Tensor<1, dim>> out(n_bodies);
    for (unsigned int b = 0; b < n_bodies; ++b)
      for (unsigned int c = 0; c < dim; ++c)
        out[b][c] = force[b * dim + c];
    return out;
  }

  template <int dim>
  void
  ContactTerm<dim>::add_nodal_forces(const VectorType &u, const unsigned int k,
                                     VectorType &force) const
  {
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u;
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    std::vector<dealii::types::global_dof_index> dofs(disc.fe.n_dofs_per_cell());
    std::vector<dealii::types::global_dof_index> rows;
    std::vector<double>                          values;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = cell_nodes[cell->active_cell_index()];
        if (nodes.empty())
          continue;
        cell->get_dof_values(ghosted, local);
        cell->get_dof_indices(dofs);
        for (const Node &node : nodes)
          {
            dealii::Tensor<1, dim> n;
            const double d = distance(k, node.position(local), n, nullptr);
            const double f = normal_force(d, node.weight);
            if (f == 0.0)
              continue;
            for (unsigned int c = 0; c < dim; ++c)
              {
                rows.push_back(dofs[node.local_dofs[c]]);
                values.push_back(f * n[c]);
              }
          }
      }
    force.add(rows, values);
  }

  template <int dim>
  VectorType
  contact_node_areas(const Discretization<dim>                     &disc,
                     const std::vector<dealii::types::boundary_id> &ids)
  {
    using Node = typename ContactTerm<dim>::Node;
    dealii::FEFaceValues<dim> face_values(disc.mapping, disc.fe,
                                          disc.face_quadrature,
                                          dealii::update_values |
                                            dealii::update_JxW_values);
    std::vector<dealii::types::global_dof_index> dofs(disc.fe.n_dofs_per_cell());
    std::vector<dealii::types::global_dof_index> rows;
    std::vector<double>                          values;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned() || !cell->at_boundary())
          continue;
        std::map<unsigned int, Node> nodes; // by base-element index
        for (const unsigned int f : cell->face_indices())
          if (cell->face(f)->at_boundary() &&
              (ids.empty() || std::find(ids.begin(), ids.end(),
                                        cell->face(f)->boundary_id()) !=
                                ids.end()))
            add_face_nodes(disc, cell, f, face_values, nodes);
        cell->get_dof_indices(dofs);
        for (const auto &[base, node] : nodes)
          for (unsigned int c = 0; c < dim; ++c)
            {
              rows.push_back(dofs[node.local_dofs[c]]);
              values.push_back(node.weight);
            }
      }
    VectorType areas;
    disc.reinit_vector(areas);
    areas.add(rows, values);
    areas.compress(dealii::VectorOperation::add);
    return areas;
  }

  template <int dim>
  void
  ContactTerm<dim>::adapt_stiffness(const double min_distance)
  {
    kappa_state->adapt(min_distance, d_hat);
  }

  template <int dim>
  void
  ContactTerm<dim>::restore_stiffness(const double kappa,
                                      const double previous_min_distance)
  {
    kappa_state->restore(kappa, previous_min_distance);
  }

  template class ContactTerm<2>;
  template class ContactTerm<3>;
  template VectorType
  contact_node_areas(const Discretization<2> &,
                     const std::vector<dealii::types::boundary_id> &);
  template VectorType
  contact_node_areas(const Discretization<3> &,
                     const std::vector<dealii::types::boundary_id> &);
} // namespace vbe
