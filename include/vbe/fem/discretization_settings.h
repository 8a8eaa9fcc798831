#pragma once

#include <vbe/fem/discretization_parameters.h>
#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Boundary ids that a section above fem names (a load, the contact
   * surface), with the entry that names them, for the check on the mesh. */
  struct NamedBoundaryIds
  {
    std::string                             entry;
    std::vector<dealii::types::boundary_id> ids;
  };

  /**
   * @brief What the mesh, the Discretization and the memory guard are built
   * from: the fem layer's own sections (Mesh, Discretization, Boundary
   * conditions) and the few facts of other sections they check against,
   * as plain values. experiment composes it from a Scene
   * (discretization_settings in experiment/scene.h).
   */
  struct DiscretizationSettings
  {
    std::string              file; // the scene file, named in errors
    unsigned int             dimension = 3;
    MeshParameters           mesh;
    DiscretizationParameters discretization;
    BoundaryParameters       boundary;
    /** Checked to exist on the coarse mesh, as the boundary conditions'. */
    std::vector<NamedBoundaryIds> other_boundary_ids;
    /** The material ids the scene defines; every cell's id must be one. */
    std::vector<dealii::types::material_id> defined_material_ids = {0};
    /** The linear solver's name: a direct solver's fill counts in the
     * memory estimate ("klu", "mumps", "auto" below 1000 dofs). */
    std::string linear_solver = "auto";
    /** Contact between surfaces (Contact/Between bodies, Self contact):
     * its surface is replicated on every rank, which the memory estimate
     * counts per rank. */
    bool replicated_contact_surface = false;
  };
} // namespace vbe
