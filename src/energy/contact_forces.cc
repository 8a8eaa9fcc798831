#include <vbe/energy/contact_forces.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <map>

namespace vbe
{
  namespace
  {
    using Index = dealii::types::global_dof_index;

    // The ordered body pairs (on, by) that have a row: every pair of
    // different bodies, and (b, b) with self contact; -1 elsewhere.
    std::vector<int>
    pair_rows(const unsigned int n_bodies, const bool self_contact)
    {
      std::vector<int> row(n_bodies * n_bodies, -1);
      int              next = 0;
      for (unsigned int on = 0; on < n_bodies; ++on)
        for (unsigned int by = 0; by < n_bodies; ++by)
          if (on != by || self_contact)
            row[on * n_bodies + by] = next++;
      return row;
    }

    template <int dim>
    dealii::Tensor<1, dim>
    node_value(const VectorType &v, const std::array<Index, dim> &dofs)
    {
      dealii::Tensor<1, dim> t;
      for (unsigned int c = 0; c < dim; ++c)
        t[c] = v[dofs[c]];
      return t;
    }

    // Whether a body can touch itself: with self contact, or where a body's
    // surface is several pieces (a cavity), whose pairs count without it.
    template <int dim>
    bool
    self_rows(const ContactSurface<dim> &surface, const bool self_contact)
    {
      if (self_contact)
        return true;
      std::vector<int> component_of_body(surface.n_bodies, -1);
      for (std::size_t v = 0; v < surface.body.size(); ++v)
        {
          int &c = component_of_body[surface.body[v]];
          if (c >= 0 && c != static_cast<int>(surface.component[v]))
            return true;
          c = surface.component[v];
        }
      return false;
    }

    // The body of the pair's other side as seen from vertex k: a pair
    // joins two primitives, each of one body.
    template <int dim>
    unsigned int
    other_body(const PairGradient<dim> &pair, const unsigned int k,
               const std::vector<unsigned int> &body)
    {
      const unsigned int mine = body[pair.vertices[k]];
      for (const unsigned int v : pair.vertices)
        if (body[v] != mine)
          return body[v];
      return mine;
    }
  } // namespace

  template <int dim>
  ContactForces<dim>::ContactForces(
    const Discretization<dim>                     &disc_,
    const std::vector<dealii::types::boundary_id> &boundary_ids,
    const ContactTerm<dim>                        *obstacles_,
    const FrictionTerm<dim>                       *friction_,
    const SurfaceContactTerm<dim>                 *surfaces_,
    const SurfaceFrictionTerm<dim>                *surface_friction_)
    : disc(disc_)
    , obstacles(obstacles_)
    , friction(friction_)
    , surfaces(surfaces_)
    , surface_friction(surface_friction_)
    , areas(contact_node_areas(disc_, boundary_ids))
  {
    // Every owned cell, not only those with a boundary face: a cell may
    // touch the surface at a node only, and be the one that owns it.
    const auto &fe = disc.fe;
    std::vector<Index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          std::map<unsigned int, std::array<Index, dim>> nodes;
          for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
            {
              const auto [component, base] = fe.system_to_component_index(i);
              nodes[base][component]       = dofs[i];
            }
          for (const auto &[base, node] : nodes)
            if (disc.owned_dofs.is_element(node[0]) && areas[node[0]] > 0)
              owned_nodes.push_back(node);
        }
    std::sort(owned_nodes.begin(), owned_nodes.end());
    owned_nodes.erase(std::unique(owned_nodes.begin(), owned_nodes.end()),
                      owned_nodes.end());
    if (surfaces)
      {
        const auto &vertices = surfaces->surface().vertices;
        vertex_areas.assign(vertices.size(), 0.0);
        for (std::size_t k = 0; k < vertices.size(); ++k)
          if (disc.owned_dofs.is_element(vertices[k].dofs[0]))
            vertex_areas[k] = areas[vertices[k].dofs[0]];
        dealii::Utilities::MPI::sum(vertex_areas, disc.communicator(),
                                    vertex_areas);
      }
  }

  template <int dim>
  std::vector<std::string>
  ContactForces<dim>::labels() const
  {
    std::vector<std::string> out;
    for (unsigned int k = 0; obstacles && k < obstacles->n_obstacles(); ++k)
      out.push_back("obstacle " + std::to_string(k));
    if (surfaces)
      {
        const auto        &surface = surfaces->surface();
        const unsigned int n       = surface.n_bodies;
        const bool with_self = self_rows(surface, surfaces->self_contact_pairs());
        for (unsigned int on = 0; on < n; ++on)
          for (unsigned int by = 0; by < n; ++by)
            if (on != by || with_self)
              out.push_back("body " + std::to_string(on) + " by " +
                            std::to_string(by));
      }
    return out;
  }

  template <int dim>
  ContactForceState<dim>
  ContactForces<dim>::measure(const VectorType &u) const
  {
    ContactForceState<dim> out;
    disc.reinit_vector(out.barrier);
    disc.reinit_vector(out.pressure);
    if (with_friction())
      disc.reinit_vector(out.friction);
    for (const auto &label : labels())
      out.resultants.push_back(ContactResultant<dim>{label, {}, {}, 0, 0.0});
    std::size_t first_pair = 0;
    for (unsigned int k = 0; obstacles && k < obstacles->n_obstacles(); ++k)
      {
        add_obstacle(u, k, out, out.resultants[k]);
        ++first_pair;
      }
    if (surfaces)
      add_surfaces(u, out, first_pair);
    for (const auto &node : owned_nodes)
      {
        const double p = node_value<dim>(out.barrier, node).norm() /
                         areas[node[0]];
        for (unsigned int c = 0; c < dim; ++c)
          out.pressure[node[c]] = p;
      }
    out.pressure.compress(dealii::VectorOperation::insert);
    return out;
  }

  template <int dim>
  void
  ContactForces<dim>::add_obstacle(const VectorType       &u,
                                   const unsigned int      k,
                                   ContactForceState<dim> &out,
                                   ContactResultant<dim>  &row) const
  {
    VectorType normal, tangential;
    disc.reinit_vector(normal);
    obstacles->add_nodal_forces(u, k, normal);
    normal.compress(dealii::VectorOperation::add);
    if (friction)
      {
        disc.reinit_vector(tangential);
        friction->add_nodal_forces(u, k, tangential);
        tangential.compress(dealii::VectorOperation::add);
      }
    std::vector<double> sums(2 * dim, 0.0);
    for (const auto &node : owned_nodes)
      {
        const auto f = node_value<dim>(normal, node);
        if (f.norm() == 0.0)
          continue;
        ++row.active;
        row.max_pressure = std::max(row.max_pressure, f.norm() / areas[node[0]]);
        for (unsigned int c = 0; c < dim; ++c)
          {
            sums[c] += f[c];
            if (friction)
              sums[dim + c] += tangential[node[c]];
          }
      }
    const MPI_Comm comm = disc.communicator();
    dealii::Utilities::MPI::sum(sums, comm, sums);
    for (unsigned int c = 0; c < dim; ++c)
      {
        row.normal[c]   = sums[c];
        row.friction[c] = sums[dim + c];
      }
    row.active       = dealii::Utilities::MPI::sum(row.active, comm);
    row.max_pressure = dealii::Utilities::MPI::max(row.max_pressure, comm);
    out.barrier += normal;
    if (friction)
      out.friction += tangential;
  }

  template <int dim>
  void
  ContactForces<dim>::add_surfaces(const VectorType       &u,
                                   ContactForceState<dim> &out,
                                   const std::size_t       first) const
  {
    const auto        &surface  = surfaces->surface();
    const auto        &body     = surface.body;
    const unsigned int n_bodies = surface.n_bodies;
    const auto rows =
      pair_rows(n_bodies, self_rows(surface, surfaces->self_contact_pairs()));
    const auto row_of = [&](const PairGradient<dim> &pair, const unsigned int k)
      -> ContactResultant<dim> & {
      const unsigned int on = body[pair.vertices[k]];
      return out.resultants[first + rows[on * n_bodies +
                                         other_body(pair, k, body)]];
    };
    // A vertex's force from the body on the pair's other side, by (vertex,
    // that body): the pressure a row's nodes carry.
    std::map<std::pair<unsigned int, unsigned int>, dealii::Tensor<1, dim>> by_side;
    std::vector<dealii::Tensor<1, dim>> barrier(surface.vertices.size()),
      tangential(surface.vertices.size());
    for (const auto &pair : surfaces->pair_gradients(u))
      {
        const unsigned int n = PairGradient<dim>::n_vertices;
        for (unsigned int k = 0; k < n; ++k)
          {
            row_of(pair, k).normal -= pair.gradient[k];
            barrier[pair.vertices[k]] -= pair.gradient[k];
            by_side[{pair.vertices[k], other_body(pair, k, body)}] -=
              pair.gradient[k];
          }
        // once per side: (A, B) and (B, A), or (A, A) once
        ++row_of(pair, 0).active;
        const unsigned int last = n - 1;
        if (body[pair.vertices[last]] != body[pair.vertices[0]])
          ++row_of(pair, last).active;
      }
    for (const auto &[key, f] : by_side)
      {
        const unsigned int on = body[key.first];
        auto &row = out.resultants[first + rows[on * n_bodies + key.second]];
        if (vertex_areas[key.first] > 0)
          row.max_pressure =
            std::max(row.max_pressure, f.norm() / vertex_areas[key.first]);
      }
    if (surface_friction)
      for (const auto &pair : surface_friction->pair_gradients(u))
        for (unsigned int k = 0; k < PairGradient<dim>::n_vertices; ++k)
          {
            row_of(pair, k).friction -= pair.gradient[k];
            tangential[pair.vertices[k]] -= pair.gradient[k];
          }
    // Replicated: each rank sets the entries it owns.
    for (std::size_t v = 0; v < surface.vertices.size(); ++v)
      for (unsigned int c = 0; c < dim; ++c)
        if (const auto dof = surface.vertices[v].dofs[c];
            disc.owned_dofs.is_element(dof))
          {
            out.barrier[dof] += barrier[v][c];
            if (surface_friction)
              out.friction[dof] += tangential[v][c];
          }
    out.barrier.compress(dealii::VectorOperation::add);
    if (surface_friction)
      out.friction.compress(dealii::VectorOperation::add);
  }

  template class ContactForces<2>;
  template class ContactForces<3>;
} // namespace vbe
