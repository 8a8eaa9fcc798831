#include <vbe/energy/dead_load_terms.h>

#include <algorithm>
#include <cmath>

namespace vbe
{
  namespace
  {
    template <int dim>
    std::string
    space_time_variables()
    {
      return dim == 2 ? "x,y,t" : "x,y,z,t";
    }
  } // namespace

  template <int dim>
  DeadLoadTerm<dim>::DeadLoadTerm(const Discretization<dim> &discretization,
                                  std::string                name,
                                  const bool                 time_dependent_)
    : disc(discretization)
    , term_name(std::move(name))
    , time_dependent(time_dependent_)
  {}

  template <int dim>
  void
  DeadLoadTerm<dim>::set_time(const double time)
  {
    if (time_dependent)
      assemble(time);
  }

  template <int dim>
  void
  DeadLoadTerm<dim>::assemble(const double time)
  {
    ++revision;
    cell_loads.assign(disc.triangulation.n_active_cells(),
                      dealii::Vector<double>());
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          local = 0.0;
          if (local_load(cell, time, local))
            cell_loads[cell->active_cell_index()] = local;
        }
  }

  template <int dim>
  void
  DeadLoadTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                           const EvaluationLevel level,
                                           CellContribution     &out) const
  {
    const auto &f = cell_loads[cell.cell->active_cell_index()];
    if (f.size() == 0)
      return;
    const auto &u = *cell.local_u;
    for (unsigned int i = 0; i < f.size(); ++i)
      {
        out.value -= f(i) * u(i);
        out.magnitude += std::abs(f(i) * u(i));
      }
    if (level != EvaluationLevel::value)
      out.gradient -= f;
  }

  template <int dim>
  BodyForceTerm<dim>::BodyForceTerm(const Discretization<dim> &discretization,
                                    const std::string         &expressions,
                                    const bool                 time_dependent)
    : DeadLoadTerm<dim>(discretization, "body_force", time_dependent)
    , density(dim)
    , fe_values(discretization.mapping,
                discretization.fe,
                discretization.quadrature,
                dealii::update_values | dealii::update_quadrature_points |
                  dealii::update_JxW_values)
  {
    density.initialize(space_time_variables<dim>(), expressions,
                       {{"pi", M_PI}}, true);
    this->assemble(0.0);
  }

  template <int dim>
  bool
  BodyForceTerm<dim>::local_load(
    const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
    const double                                                  time,
    dealii::Vector<double>                                       &local)
  {
    density.set_time(time);
    fe_values.reinit(cell);
    const auto &component = this->disc.dof_component;
    for (const unsigned int q : fe_values.quadrature_point_indices())
      {
        const auto &X = fe_values.quadrature_point(q);
        for (unsigned int i = 0; i < local.size(); ++i)
          local(i) += density.value(X, component[i]) *
                      fe_values.shape_value(i, q) * fe_values.JxW(q);
      }
    return true;
  }

  template <int dim>
  SurfaceLoadTerm<dim>::SurfaceLoadTerm(
    const Discretization<dim>              &discretization,
    const Kind                              kind_,
    std::vector<dealii::types::boundary_id> boundary_ids_,
    const std::string                      &expressions,
    const bool                              time_dependent)
    : DeadLoadTerm<dim>(discretization,
                        kind_ == Kind::traction ? "traction" : "pressure",
                        time_dependent)
    , kind(kind_)
    , boundary_ids(std::move(boundary_ids_))
    , load(kind_ == Kind::traction ? dim : 1)
    , fe_face_values(discretization.mapping,
                     discretization.fe,
                     discretization.face_quadrature,
                     dealii::update_values | dealii::update_quadrature_points |
                       dealii::update_normal_vectors |
                       dealii::update_JxW_values)
  {
    load.initialize(space_time_variables<dim>(), expressions, {{"pi", M_PI}},
                    true);
    this->assemble(0.0);
  }

  template <int dim>
  bool
  SurfaceLoadTerm<dim>::local_load(
    const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
    const double                                                  time,
    dealii::Vector<double>                                       &local)
  {
    load.set_time(time);
    const auto &component = this->disc.dof_component;
    bool        loaded    = false;
    for (const unsigned int f : cell->face_indices())
      {
        const auto face = cell->face(f);
        if (!face->at_boundary() ||
            std::find(boundary_ids.begin(), boundary_ids.end(),
                      face->boundary_id()) == boundary_ids.end())
          continue;
        loaded = true;
        fe_face_values.reinit(cell, f);
        for (const unsigned int q : fe_face_values.quadrature_point_indices())
          {
            const auto            &X = fe_face_values.quadrature_point(q);
            dealii::Tensor<1, dim> t;
            if (kind == Kind::traction)
              for (unsigned int d = 0; d < dim; ++d)
                t[d] = load.value(X, d);
            else
              t = -load.value(X, 0) * fe_face_values.normal_vector(q);
            for (unsigned int i = 0; i < local.size(); ++i)
              local(i) += t[component[i]] * fe_face_values.shape_value(i, q) *
                          fe_face_values.JxW(q);
          }
      }
    return loaded;
  }

  template class DeadLoadTerm<2>;
  template class DeadLoadTerm<3>;
  template class BodyForceTerm<2>;
  template class BodyForceTerm<3>;
  template class SurfaceLoadTerm<2>;
  template class SurfaceLoadTerm<3>;
} // namespace vbe
