#pragma once

#include <vbe/energy/contact_parameters.h>
#include <vbe/energy/load_parameters.h>
#include <vbe/experiment/comparison_parameters.h>
#include <vbe/experiment/sweep_parameters.h>
#include <vbe/fem/discretization_parameters.h>
#include <vbe/fem/discretization_settings.h>
#include <vbe/io/output_parameters.h>
#include <vbe/material/material_parameters.h>
#include <vbe/fem/mesh_parameters.h>
#include <vbe/base/parameter_tools.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>
#include <vbe/solvers/nonlinear/nonlinear_solver_parameters.h>
#include <vbe/time/time_parameters.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief A parsed, validated scene: every entry of a scene file.
   *
   * Scene only composes the sections; each section's struct (declared in
   * the module that uses it) declares, parses and checks its own entries.
   * Parsing is done in two passes: the first reads only the dimension and
   * the list of material ids, the second declares one "Material <id>"
   * subsection per listed id and parses the whole file strictly. Every error
   * is an InputError naming the file, the entry and the reason.
   */
  struct Scene
  {
    std::string file; // the scene file as given
    std::string text; // its contents, copied to the output directory
    /** Every entry's value, overrides applied, in one canonical form
     * (independent of comments, order and --set versus editing). */
    std::string settings;

    unsigned int                    dimension = 3;
    MeshParameters                  mesh;
    DiscretizationParameters        discretization;
    std::vector<MaterialParameters> materials;
    BoundaryParameters              boundary;
    LoadParameters                  loads;
    ContactParameters               contact;
    InitialConditionParameters      initial;
    TimeParameters                  time;
    NonlinearSolverParameters       nonlinear;
    LinearSolverParameters          linear;
    OutputParameters                output;
    ComparisonParameters            comparison;
    SweepParameters                 sweep;

    /**
     * Declares every entry; one "Material <id>" per id in @p material_ids.
     * Defaults with one value per component (displacements, gravity, the
     * generated bar) follow @p dimension.
     */
    static void
    declare_parameters(dealii::ParameterHandler       &prm,
                       const std::vector<unsigned int> &material_ids = {0},
                       unsigned int                     dimension    = 3);

    /** Reads the declared entries and checks what the patterns cannot. */
    void
    parse_parameters(dealii::ParameterHandler &prm);

    /**
     * Reads, parses and validates a scene file. Each of @p overrides is
     * "Subsection/.../Entry=value" and replaces that entry after the file
     * is read (for sweeps and tests). Throws InputError.
     */
    static Scene
    from_file(const std::string              &file_name,
              const std::vector<std::string> &overrides = {});

    /** The material of id @p id; throws InputError if the scene has none. */
    const MaterialParameters &
    material(dealii::types::material_id id) const;
  };

  /**
   * The fem layer's part of @p scene: its mesh, discretization and
   * boundary sections, the boundary ids that loads and contact name, the
   * defined material ids and the linear solver (for the memory guard).
   */
  DiscretizationSettings
  discretization_settings(const Scene &scene);

  /** Scene files use "set Dimension"; this is the markdown reference. */
  std::string
  parameter_reference_markdown();

  /** The plain-text reference (`vbe parameters`). */
  std::string
  parameter_reference_text();

} // namespace vbe
