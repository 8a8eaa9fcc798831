#pragma once

#include <vbe/material/material.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Where the coarse mesh comes from and how often it is refined. */
  struct MeshParameters
  {
    std::string  source; // "generator" or "file"
    std::string  generator_name;
    std::string  generator_arguments;
    std::string  file; // resolved against the scene file's folder
    unsigned int global_refinements = 0;
    /** A box whose cells get a material id. */
    struct MaterialRegion
    {
      unsigned int        id = 0;
      std::vector<double> lower, upper;
    };
    std::vector<MaterialRegion> material_regions;
  };

  /** Finite element and quadrature choices. */
  struct DiscretizationParameters
  {
    unsigned int fe_degree          = 1;
    unsigned int quadrature_points  = 0; // per direction; 0 means degree + 1
    bool         lumped_mass        = false;
  };

  /** The model and constants of one material id. */
  struct MaterialParameters
  {
    dealii::types::material_id id = 0;
    std::string                model;
    ElasticConstants           constants;
  };

  /** Clamped and prescribed-motion boundaries. */
  struct BoundaryParameters
  {
    std::vector<dealii::types::boundary_id> clamped_ids;
    std::vector<dealii::types::boundary_id> prescribed_ids;
    std::string prescribed_displacement; // dim expressions of x, y, z, t
  };

  /** Body forces. */
  struct LoadParameters
  {
    std::vector<double> gravity; // dim components; all zero means no term
    bool
    has_gravity() const;
  };

  /** Initial displacement and velocity fields. */
  struct InitialConditionParameters
  {
    std::string displacement; // dim expressions of x, y, z
    std::string velocity;     // dim expressions of x, y, z
  };

  /** Time stepping. */
  struct TimeParameters
  {
    bool   quasi_static      = false;
    double time_step         = 0.01;
    double end_time          = 1.0;
    double minimum_time_step = 1e-6;
    double growth_factor     = 2.0;
  };

  /** Nonlinear solver (minimizer backend) choices. */
  struct NonlinearSolverParameters
  {
    std::string  backend          = "newton";
    std::string  convergence_test = "relative_gradient";
    double       tolerance        = 1e-8;
    double       absolute_tolerance = 1e-10;
    unsigned int max_iterations   = 50;
    std::string  initial_guess    = "predictor";
    std::string  hessian_projection = "none";
    double       armijo_constant  = 1e-4;
    double       backtracking_factor = 0.5;
    unsigned int max_backtracking_steps = 40;
    std::string  iteration_log; // empty: no per-iteration CSV
    unsigned int regularization_attempts = 4;
    /** KINSOL backend settings. */
    struct Kinsol
    {
      std::string  strategy            = "linesearch";
      unsigned int anderson_subspace   = 0;
      unsigned int maximum_setup_calls = 1;
      double       function_tolerance  = 0; // 0: from the convergence test
      double       step_tolerance      = 1e-14;
      double       maximum_newton_step = 0; // 0: KINSOL's default
      bool         physical_scaling    = true;
      unsigned int maximum_beta_failures = 0;
    } kinsol;
  };

  /** Linear solver choices (Trilinos). */
  struct LinearSolverParameters
  {
    std::string  solver         = "klu";
    std::string  preconditioner = "amg";
    double       relative_tolerance = 1e-10;
    unsigned int max_iterations = 1000;
    std::string  forcing_term   = "fixed"; // or "eisenstat_walker"
    unsigned int amg_rebuild_interval = 1;
  };

  /** What is written where. */
  struct OutputParameters
  {
    std::string  directory = "output";
    unsigned int interval  = 1; // every n-th step; 0: only the last
    std::vector<std::vector<double>> probe_points;
    bool         quiet     = false;
  };

  /** Variants of a scene to compare, and the reference they are judged by. */
  struct ComparisonParameters
  {
    struct Variant
    {
      std::string              label;
      std::vector<std::string> overrides; // "Subsection/Entry=value"
    };
    std::vector<Variant> variants;
    double               reference_tolerance = 1e-11;
    unsigned int         reference_time_step_divisor = 1;
    unsigned int         reference_refinements       = 0;
    unsigned int         history_step                = 1;
    std::string          directory; // empty: <Output/Directory>/comparison

    /** Parses "label: A/B=v & C/D=w" into a Variant; throws std::invalid_argument. */
    static Variant
    parse_variant(const std::string &text);
  };

  /**
   * @brief A parsed, validated scene: every entry of a scene file.
   *
   * Parsing is done in two passes: the first reads only the dimension and
   * the list of material ids, the second declares one "Material <id>"
   * subsection per listed id and parses the whole file strictly. Every error
   * is an InputError naming the file, the entry and the reason.
   */
  struct Scene
  {
    std::string file; // the scene file as given
    std::string text; // its contents, copied to the output directory

    unsigned int                    dimension = 3;
    MeshParameters                  mesh;
    DiscretizationParameters        discretization;
    std::vector<MaterialParameters> materials;
    BoundaryParameters              boundary;
    LoadParameters                  loads;
    InitialConditionParameters      initial;
    TimeParameters                  time;
    NonlinearSolverParameters       nonlinear;
    LinearSolverParameters          linear;
    OutputParameters                output;
    ComparisonParameters            comparison;

    /** Declares every entry; one "Material <id>" per id in @p material_ids. */
    static void
    declare_parameters(dealii::ParameterHandler       &prm,
                       const std::vector<unsigned int> &material_ids = {0});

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

  /** Scene files use "set Dimension"; this is the markdown reference. */
  std::string
  parameter_reference_markdown();

  /** The plain-text reference (`vbe parameters`). */
  std::string
  parameter_reference_text();

} // namespace vbe
