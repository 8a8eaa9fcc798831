#include <vbe/base/input_error.h>
#include <vbe/fem/mesh_bodies.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>

namespace vbe
{
  namespace
  {
    template <int dim>
    using Bodies = std::vector<const dealii::Triangulation<dim> *>;

    // Vertices nearer than this (in each coordinate) are one vertex to
    // merge_triangulations: far below any cell of a scene, far above the
    // round-off of a shift, at any length unit.
    template <int dim>
    double
    vertex_tolerance(const Bodies<dim> &bodies)
    {
      auto box = dealii::GridTools::compute_bounding_box(*bodies.front());
      for (const auto *body : bodies)
        box.merge_with(dealii::GridTools::compute_bounding_box(*body));
      const auto corners = box.get_boundary_points();
      return 1e-10 * std::max(1e-300, corners.first.distance(corners.second));
    }

    template <int dim>
    unsigned int
    merged_vertices(const Bodies<dim> &bodies, const double tolerance)
    {
      dealii::Triangulation<dim> merged;
      dealii::GridGenerator::merge_triangulations(bodies, merged, tolerance);
      return merged.n_used_vertices();
    }

    std::string
    name_of(const DiscretizationSettings &settings, const std::size_t b)
    {
      return std::to_string(b + 1) + " '" + settings.mesh.bodies[b].text + "'";
    }

    // The merge joined vertices: find whose, for the error. Each body
    // alone first (a slit generator's coincident vertices would be closed
    // by the merge), then each pair.
    template <int dim>
    [[noreturn]] void
    refuse_touching(const DiscretizationSettings &settings,
                    const Bodies<dim>            &bodies,
                    const double                  tolerance)
    {
      for (std::size_t i = 0; i < bodies.size(); ++i)
        if (merged_vertices<dim>({bodies[i]}, tolerance) <
            bodies[i]->n_used_vertices())
          throw InputError(settings.file,
                           "Mesh/Bodies",
                           "body " + name_of(settings, i) +
                             " has coincident vertices of its own (a slit?), "
                             "which merging the bodies would join");
      for (std::size_t i = 0; i < bodies.size(); ++i)
        for (std::size_t j = i + 1; j < bodies.size(); ++j)
          {
            const unsigned int apart =
              bodies[i]->n_used_vertices() + bodies[j]->n_used_vertices();
            const unsigned int joined =
              merged_vertices<dim>({bodies[i], bodies[j]}, tolerance);
            if (joined < apart)
              throw InputError(
                settings.file,
                "Mesh/Bodies",
                "bodies " + name_of(settings, i) + " and " +
                  name_of(settings, j) + " touch: they share " +
                  std::to_string(apart - joined) +
                  " vertices; bodies must be apart (shift them), contact "
                  "acts between separate bodies");
          }
      throw InputError(settings.file,
                       "Mesh/Bodies",
                       "merging the bodies joins some of their vertices; "
                       "bodies must be apart");
    }

    // A face by its vertices' coordinates, sorted: the merge copies
    // vertices verbatim (none is joined once refuse_touching passed), so
    // a face of the merged mesh has exactly the key of its body's face,
    // whatever order the merge gives its vertices.
    template <int dim, typename FaceIterator>
    std::vector<double>
    face_key(const FaceIterator &face)
    {
      std::vector<dealii::Point<dim>> points;
      for (const unsigned int v : face->vertex_indices())
        points.push_back(face->vertex(v));
      std::sort(points.begin(),
                points.end(),
                [](const dealii::Point<dim> &a, const dealii::Point<dim> &b) {
                  for (unsigned int d = 0; d < dim; ++d)
                    if (a[d] != b[d])
                      return a[d] < b[d];
                  return false;
                });
      std::vector<double> key;
      for (const auto &p : points)
        for (unsigned int d = 0; d < dim; ++d)
          key.push_back(p[d]);
      return key;
    }

    // merge_triangulations never copies boundary ids (deal.II 9.4 says
    // so): each boundary face of the merged mesh takes its body face's.
    template <int dim>
    void
    copy_boundary_ids(const Bodies<dim>          &bodies,
                      dealii::Triangulation<dim> &merged)
    {
      std::map<std::vector<double>, dealii::types::boundary_id> ids;
      for (const auto *body : bodies)
        for (const auto &cell : body->active_cell_iterators())
          for (const auto &face : cell->face_iterators())
            if (face->at_boundary())
              ids[face_key<dim>(face)] = face->boundary_id();
      for (const auto &cell : merged.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const auto found = ids.find(face_key<dim>(face));
              if (found == ids.end())
                throw std::logic_error(
                  "merge_bodies: a boundary face of the merged mesh is no "
                  "body's boundary face");
              face->set_boundary_id(found->second);
            }
    }
  } // namespace

  template <int dim>
  void
  merge_bodies(const DiscretizationSettings &settings,
               const Bodies<dim>            &bodies,
               dealii::Triangulation<dim>   &merged)
  {
    for (std::size_t b = 0; b < bodies.size(); ++b)
      if (bodies[b]->n_levels() > 1)
        throw InputError(settings.file,
                         "Mesh/Bodies",
                         "body " + name_of(settings, b) +
                           ": the generator makes a refined mesh; bodies "
                           "must be coarse meshes (refine with Mesh/Global "
                           "refinements)");
    const double tolerance = vertex_tolerance(bodies);
    dealii::GridGenerator::merge_triangulations(bodies, merged, tolerance);
    unsigned int apart = 0;
    for (const auto *body : bodies)
      apart += body->n_used_vertices();
    if (merged.n_used_vertices() < apart)
      refuse_touching(settings, bodies, tolerance);
    copy_boundary_ids(bodies, merged);
  }

  template void
  merge_bodies<2>(const DiscretizationSettings &,
                  const Bodies<2> &,
                  dealii::Triangulation<2> &);
  template void
  merge_bodies<3>(const DiscretizationSettings &,
                  const Bodies<3> &,
                  dealii::Triangulation<3> &);
} // namespace vbe
