#include <vbe/base/input_error.h>
#include <vbe/fem/mesh_bodies.h>
#include <vbe/fem/mesh_manifolds.h>
#include <vbe/fem/placed_manifold.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/physics/transformations.h>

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

    // A cell, face or edge by its vertices' coordinates, sorted: the merge
    // copies vertices verbatim (none is joined once refuse_touching
    // passed), so an object of the merged mesh has exactly the key of its
    // body's object, whatever order the merge gives its vertices.
    template <int dim, typename ObjectIterator>
    std::vector<double>
    object_key(const ObjectIterator &object)
    {
      std::vector<dealii::Point<dim>> points;
      for (const unsigned int v : object->vertex_indices())
        points.push_back(object->vertex(v));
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
              ids[object_key<dim>(face)] = face->boundary_id();
      for (const auto &cell : merged.active_cell_iterators())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const auto found = ids.find(object_key<dim>(face));
              if (found == ids.end())
                throw std::logic_error(
                  "merge_bodies: a boundary face of the merged mesh is no "
                  "body's boundary face");
              face->set_boundary_id(found->second);
            }
    }

    // Calls @p act on every cell, face and (3D) edge of @p tria once.
    template <int dim, typename Act>
    void
    for_each_object(const dealii::Triangulation<dim> &tria, const Act &act)
    {
      for (const auto &cell : tria.cell_iterators())
        {
          act(cell, 0);
          for (const auto &face : cell->face_iterators())
            act(face, 1);
          if constexpr (dim == 3)
            for (unsigned int l = 0; l < cell->n_lines(); ++l)
              act(cell->line(l), 2);
        }
    }

    // The manifold id of every object of the bodies, to their objects in
    // the merged mesh (by object_key; kind 0 cells, 1 faces, 2 edges).
    template <int dim>
    void
    copy_manifold_ids(const Bodies<dim>          &bodies,
                      dealii::Triangulation<dim> &merged)
    {
      std::map<std::pair<int, std::vector<double>>, dealii::types::manifold_id>
        ids;
      for (const auto *body : bodies)
        for_each_object(*body, [&](const auto &object, const int kind) {
          ids[{kind, object_key<dim>(object)}] = object->manifold_id();
        });
      for_each_object(merged, [&](const auto &object, const int kind) {
        const auto found = ids.find({kind, object_key<dim>(object)});
        if (found == ids.end())
          throw std::logic_error(
            "merge_bodies: an object of the merged mesh is no body's");
        object->set_manifold_id(found->second);
      });
    }

    // rotate(degrees[, axis]) as a matrix: about the origin, the axis
    // normalized; the identity for none.
    template <int dim>
    dealii::Tensor<2, dim>
    rotation_matrix(const std::vector<double> &rotation)
    {
      if (rotation.empty())
        return dealii::Tensor<2, dim>(dealii::unit_symmetric_tensor<dim>());
      const double angle = rotation[0] * dealii::numbers::PI / 180.0;
      namespace Rotations = dealii::Physics::Transformations::Rotations;
      if constexpr (dim == 2)
        return Rotations::rotation_matrix_2d(angle);
      else
        {
          const dealii::Tensor<1, 3> axis({rotation[1], rotation[2], rotation[3]});
          return Rotations::rotation_matrix_3d(axis / axis.norm(), angle);
        }
    }

    // New manifold ids of @p body's objects; user flags visit each once.
    template <int dim>
    void
    renumber_manifold_ids(
      const std::map<dealii::types::manifold_id, dealii::types::manifold_id>
                                 &new_ids,
      dealii::Triangulation<dim> &body)
    {
      body.clear_user_flags();
      for_each_object(body, [&](const auto &object, int) {
        if (object->user_flag_set())
          return;
        object->set_user_flag();
        const auto found = new_ids.find(object->manifold_id());
        if (found != new_ids.end())
          object->set_manifold_id(found->second);
      });
      body.clear_user_flags();
    }
  } // namespace

  template <int dim>
  void
  place_body(const MeshParameters::Body     &placement,
             dealii::Triangulation<dim>     &body,
             dealii::types::manifold_id     &next_id,
             std::vector<BodyManifold<dim>> &manifolds)
  {
    const auto             rotation = rotation_matrix<dim>(placement.rotation);
    dealii::Tensor<1, dim> shift; // no shift(...) given: none
    for (unsigned int d = 0; d < dim && d < placement.shift.size(); ++d)
      shift[d] = placement.shift[d];
    // One motion for the vertices and (below) for the manifolds.
    dealii::GridTools::transform(
      [&](const dealii::Point<dim> &p) {
        return dealii::Point<dim>(rotation * p + shift);
      },
      body);
    if (placement.flat)
      {
        body.set_all_manifold_ids(dealii::numbers::flat_manifold_id);
        body.reset_all_manifolds();
        return;
      }
    std::map<dealii::types::manifold_id, dealii::types::manifold_id> new_ids;
    for (const auto id : body.get_manifold_ids())
      {
        if (id == dealii::numbers::flat_manifold_id)
          continue;
        const auto &original = body.get_manifold(id);
        if (dynamic_cast<const dealii::FlatManifold<dim> *>(&original))
          {
            new_ids[id] = dealii::numbers::flat_manifold_id;
            continue;
          }
        new_ids[id] = next_id;
        if (dynamic_cast<const dealii::TransfiniteInterpolationManifold<dim> *>(
              &original))
          manifolds.push_back(
            {next_id,
             std::make_unique<dealii::TransfiniteInterpolationManifold<dim>>()});
        else
          manifolds.push_back(
            {next_id,
             std::make_unique<PlacedManifold<dim>>(original, rotation, shift)});
        ++next_id;
      }
    renumber_manifold_ids(new_ids, body);
  }

  template <int dim>
  void
  merge_bodies(const DiscretizationSettings &settings,
               const Bodies<dim>            &bodies,
               std::vector<BodyManifold<dim>> manifolds,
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
    copy_manifold_ids(bodies, merged);
    for (auto &m : manifolds)
      merged.set_manifold(m.id, *m.manifold);
    bind_manifolds_to(merged); // the transfinite ones: on the merged cells
  }

  template void
  place_body<2>(const MeshParameters::Body &,
                dealii::Triangulation<2> &,
                dealii::types::manifold_id &,
                std::vector<BodyManifold<2>> &);
  template void
  place_body<3>(const MeshParameters::Body &,
                dealii::Triangulation<3> &,
                dealii::types::manifold_id &,
                std::vector<BodyManifold<3>> &);
  template void
  merge_bodies<2>(const DiscretizationSettings &,
                  const Bodies<2> &,
                  std::vector<BodyManifold<2>>,
                  dealii::Triangulation<2> &);
  template void
  merge_bodies<3>(const DiscretizationSettings &,
                  const Bodies<3> &,
                  std::vector<BodyManifold<3>>,
                  dealii::Triangulation<3> &);
} // namespace vbe
