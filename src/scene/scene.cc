#include <vbe/material/material_registry.h>
#include <vbe/scene/input_error.h>
#include <vbe/scene/scene.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/utilities.h>

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

namespace vbe
{
  using dealii::ParameterHandler;
  namespace Patterns = dealii::Patterns;

  std::string
  exception_message(const std::exception &e)
  {
    std::ostringstream info;
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      d->print_info(info); // the reason only, not where deal.II threw
    else
      info << e.what();
    // deal.II exception texts span several lines; a user wants one.
    std::string out = std::regex_replace(info.str(), std::regex("\\s+"), " ");
    while (!out.empty() && out.back() == ' ')
      out.pop_back();
    while (!out.empty() && out.front() == ' ')
      out.erase(0, 1);
    return out;
  }

  namespace
  {
    std::vector<double>
    parse_doubles(const std::string &text)
    {
      return dealii::Utilities::string_to_double(
        dealii::Utilities::split_string_list(text, ','));
    }

    template <typename Id>
    std::vector<Id>
    parse_ids(const std::string &text)
    {
      std::vector<Id> ids;
      for (const int i : dealii::Utilities::string_to_int(
             dealii::Utilities::split_string_list(text, ',')))
        ids.push_back(static_cast<Id>(i));
      return ids;
    }

    // Checks that @p expressions are dim functions of @p variables.
    template <int dim>
    void
    check_function(const std::string &file,
                   const std::string &entry,
                   const std::string &expressions,
                   const std::string &variables)
    {
      // muparser writes its diagnosis to std::cerr before deal.II throws:
      // keep it, and report it in our one line instead.
      std::ostringstream parser_output;
      struct RestoreCerr
      {
        std::streambuf *previous;
        ~RestoreCerr()
        {
          std::cerr.rdbuf(previous);
        }
      } restore{std::cerr.rdbuf(parser_output.rdbuf())};
      try
        {
          dealii::FunctionParser<dim> f(dim);
          f.initialize(variables,
                       expressions,
                       {{"pi", M_PI}},
                       variables.find('t') != std::string::npos);
          // FunctionParser parses lazily: evaluate every component once.
          dealii::Point<dim> p;
          for (unsigned int c = 0; c < dim; ++c)
            f.value(p, c);
        }
      catch (const std::exception &e)
        {
          throw InputError(file,
                           entry,
                           "needs " + std::to_string(dim) +
                             " expressions separated by ';' in the variables " +
                             variables + ": " + exception_message(e));
        }
    }
  } // namespace

  ComparisonParameters::Variant
  ComparisonParameters::parse_variant(const std::string &text)
  {
    const auto colon = text.find(':');
    if (colon == std::string::npos)
      throw std::invalid_argument("variant '" + text +
                                  "' has no 'label:' in front");
    Variant v;
    v.label = dealii::Utilities::trim(text.substr(0, colon));
    if (v.label.empty() ||
        v.label.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                  "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+.") !=
          std::string::npos)
      throw std::invalid_argument("variant label '" + v.label +
                                  "' must be letters, digits, _-+.");
    for (const auto &a :
         dealii::Utilities::split_string_list(text.substr(colon + 1), '&'))
      {
        if (a.find('=') == std::string::npos)
          throw std::invalid_argument("in variant '" + v.label + "': '" + a +
                                      "' is not Subsection/Entry=value");
        v.overrides.push_back(a);
      }
    return v;
  }

  bool
  LoadParameters::has_gravity() const
  {
    for (const double g : gravity)
      if (g != 0.0)
        return true;
    return false;
  }

  void
  Scene::declare_parameters(ParameterHandler                &prm,
                            const std::vector<unsigned int> &material_ids)
  {
    prm.declare_entry("Dimension",
                      "3",
                      Patterns::Integer(2, 3),
                      "Space dimension of the scene: 2 (plane strain) or 3.");

    prm.enter_subsection("Mesh");
    {
      prm.declare_entry("Source",
                        "generator",
                        Patterns::Selection("generator|file"),
                        "Where the coarse mesh comes from: a deal.II "
                        "GridGenerator function ('generator') or a gmsh "
                        ".msh file ('file'). gmsh physical surfaces become "
                        "boundary ids, physical volumes material ids.");
      prm.declare_entry("Generator",
                        "subdivided_hyper_rectangle",
                        Patterns::Anything(),
                        "Name of the deal.II GridGenerator function, used "
                        "when Source = generator.");
      prm.declare_entry(
        "Generator arguments",
        "10, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true",
        Patterns::Anything(),
        "Arguments of the generator, ':' between arguments and ',' inside "
        "points, as in GridGenerator::generate_from_name_and_arguments. For "
        "subdivided_hyper_rectangle: repetitions : lower corner : upper "
        "corner : colorize (true gives boundary ids 0..2*dim-1 for the faces "
        "x=min, x=max, y=min, ...).");
      prm.declare_entry("File",
                        "",
                        Patterns::FileName(),
                        "gmsh mesh file (Source = file), relative to the "
                        "folder of the scene file. Quadrilaterals/hexahedra "
                        "only (use Transfinite + Recombine in the .geo).");
      prm.declare_entry(
        "Material regions",
        "",
        Patterns::Anything(),
        "Assign material ids by region: entries 'id : lower corner : upper "
        "corner' separated by ';'; a cell whose centre lies in the box gets "
        "the id (later entries win). Generated meshes start with material id "
        "0 everywhere; gmsh meshes with their physical volume ids.");
      prm.declare_entry("Global refinements",
                        "0",
                        Patterns::Integer(0, 10),
                        "Number of uniform refinements of the coarse mesh.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Discretization");
    {
      prm.declare_entry("Finite element degree",
                        "1",
                        Patterns::Integer(1, 4),
                        "Polynomial degree p of the FE_Q(p)^dim displacement "
                        "element.");
      prm.declare_entry(
        "Quadrature points",
        "0",
        Patterns::Integer(0, 8),
        "Gauss points per direction; 0 means p+1. Fewer than p+1 makes the "
        "tangent rank deficient (hourglass modes).");
      prm.declare_entry("Lumped mass",
                        "false",
                        Patterns::Bool(),
                        "Use the row-sum lumped mass matrix instead of the "
                        "consistent one in the inertia term.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Materials");
    {
      prm.declare_entry("Material ids",
                        "0",
                        Patterns::List(Patterns::Integer(0, 255), 1),
                        "The material ids that the mesh uses; each one needs "
                        "a subsection 'Material <id>'. Cells of an id not "
                        "listed are an error.");
      for (const unsigned int id : material_ids)
        {
          prm.enter_subsection("Material " + std::to_string(id));
          prm.declare_entry("Model",
                            "neo_hookean",
                            Patterns::Selection(material_selection_pattern()),
                            "Hyperelastic energy density. " +
                              material_documentation());
          prm.declare_entry("Young's modulus",
                            "1e6",
                            Patterns::Double(0),
                            "Young's modulus E in Pa; must be positive.");
          prm.declare_entry("Poisson's ratio",
                            "0.3",
                            Patterns::Double(-1, 0.5),
                            "Poisson's ratio nu, in (-1, 0.5).");
          prm.declare_entry("Density",
                            "1000",
                            Patterns::Double(0),
                            "Mass density in kg/m^3 (reference "
                            "configuration); must be positive.");
          prm.leave_subsection();
        }
    }
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    {
      prm.declare_entry("Clamped boundary ids",
                        "0",
                        Patterns::List(Patterns::Integer(0, 255), 0),
                        "Boundary ids with zero displacement.");
      prm.declare_entry("Prescribed boundary ids",
                        "",
                        Patterns::List(Patterns::Integer(0, 255), 0),
                        "Boundary ids whose displacement is given by "
                        "'Prescribed displacement'.");
      prm.declare_entry(
        "Prescribed displacement",
        "0; 0; 0",
        Patterns::Anything(),
        "Displacement u(x, t) on the prescribed boundary ids: dim expressions "
        "separated by ';' in the reference coordinates x, y (, z) and time "
        "t (muparser syntax; pi is defined).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Loads");
    {
      prm.declare_entry("Gravity",
                        "0, 0, -9.81",
                        Patterns::List(Patterns::Double(), 2, 3),
                        "Gravitational acceleration in m/s^2, dim "
                        "components. All zero: the scene has no gravity "
                        "term.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Initial conditions");
    {
      prm.declare_entry("Initial displacement",
                        "0; 0; 0",
                        Patterns::Anything(),
                        "Initial displacement u_0(x): dim expressions "
                        "separated by ';' in x, y (, z).");
      prm.declare_entry("Initial velocity",
                        "0; 0; 0",
                        Patterns::Anything(),
                        "Initial velocity v_0(x): dim expressions separated "
                        "by ';' in x, y (, z).");
    }
    prm.leave_subsection();

    prm.enter_subsection("Time");
    {
      prm.declare_entry("Quasi-static",
                        "false",
                        Patterns::Bool(),
                        "Solve a sequence of static equilibria (no inertia "
                        "term); 'Time step' then is the load step.");
      prm.declare_entry("Time step",
                        "0.01",
                        Patterns::Double(),
                        "Time step dt in s; must be positive.");
      prm.declare_entry("End time",
                        "1",
                        Patterns::Double(),
                        "Simulated time in s; must be positive.");
      prm.declare_entry("Minimum time step",
                        "1e-6",
                        Patterns::Double(),
                        "A step that fails is retried with dt halved down to "
                        "this; below it the run stops with a report.");
      prm.declare_entry("Time step growth factor",
                        "2",
                        Patterns::Double(1),
                        "After a successful step dt grows back by this "
                        "factor, up to 'Time step'.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Nonlinear solver");
    {
      prm.declare_entry("Backend",
                        "newton",
                        Patterns::Selection("newton|kinsol"),
                        "Minimizer of the incremental potential: 'newton' "
                        "(Newton with an energy line search, the reference) "
                        "or 'kinsol' (SUNDIALS KINSOL on grad E = 0; see the "
                        "KINSOL subsection).");
      prm.enter_subsection("KINSOL");
      prm.declare_entry(
        "Strategy",
        "linesearch",
        Patterns::Selection("newton|linesearch|picard|fixed_point"),
        "'newton': full Newton steps, no globalization; 'linesearch': Newton "
        "with KINSOL's line search on 1/2 |D_F grad E|^2 (it cannot see E, so "
        "it may accept steps that raise the energy and can stall at "
        "saddles); 'picard': the Hessian of the first setup is kept (chord "
        "iteration); 'fixed_point': u <- u - H(u_0)^-1 grad E(u) with "
        "Anderson acceleration of the given depth.");
      prm.declare_entry("Anderson subspace size",
                        "0",
                        Patterns::Integer(0, 50),
                        "Depth of Anderson acceleration for picard and "
                        "fixed_point (0: none).");
      prm.declare_entry("Maximum setup calls",
                        "1",
                        Patterns::Integer(0),
                        "Newton iterations between Jacobian setups "
                        "(1: a fresh Hessian every iteration; 0: KINSOL's "
                        "default of 10; larger values reuse the Hessian and "
                        "its factorization, a modified Newton method).");
      prm.declare_entry("Function tolerance",
                        "0",
                        Patterns::Double(0),
                        "KINSOL's stopping tolerance on the scaled max norm "
                        "of grad E. 0: derived from Convergence test and "
                        "Tolerance so that KINSOL's test implies ours "
                        "(target l2 norm / sqrt(number of dofs)).");
      prm.declare_entry("Step tolerance",
                        "1e-14",
                        Patterns::Double(0),
                        "KINSOL's stopping tolerance on the scaled step "
                        "length.");
      prm.declare_entry("Maximum Newton step",
                        "0",
                        Patterns::Double(0),
                        "Largest scaled Newton step KINSOL takes (0: its "
                        "default, 1000 |D_u u_0|).");
      prm.declare_entry("Physical scaling",
                        "true",
                        Patterns::Bool(),
                        "Scale u by 1/(body size) and grad E by 1/|grad E "
                        "at the initial guess|_inf, so KINSOL's norms are "
                        "dimensionless; false: unit scaling.");
      prm.declare_entry("Maximum beta failures",
                        "0",
                        Patterns::Integer(0),
                        "Line-search beta-condition failures allowed (0: "
                        "KINSOL's default of 10).");
      prm.leave_subsection();
      prm.declare_entry(
        "Convergence test",
        "relative_gradient",
        Patterns::Selection("gradient|relative_gradient|step"),
        "The solver's own stopping test: 'gradient': |g| <= Tolerance; "
        "'relative_gradient': |g| <= Tolerance * |g_0| (g_0 at the initial "
        "guess); 'step': max|dx| / dt <= Tolerance * (size of the body). "
        "In every case |g| <= Absolute tolerance also stops. |g| is the "
        "Euclidean norm of the gradient over the free dofs, in N.");
      prm.declare_entry("Tolerance",
                        "1e-8",
                        Patterns::Double(0),
                        "Tolerance of the convergence test.");
      prm.declare_entry("Absolute tolerance",
                        "1e-10",
                        Patterns::Double(0),
                        "Gradient norm (N) below which every test stops.");
      prm.declare_entry("Maximum iterations",
                        "50",
                        Patterns::Integer(1),
                        "Iterations per step before the step counts as "
                        "failed (and is retried with a smaller dt).");
      prm.declare_entry("Initial guess",
                        "predictor",
                        Patterns::Selection("previous|predictor"),
                        "Start of each minimization: 'previous' x_n or "
                        "'predictor' chi_n = x_n + dt v_n (falls back to "
                        "x_n where chi_n is infeasible).");
      prm.declare_entry(
        "Hessian projection",
        "none",
        Patterns::Selection("none|quadrature_point|element"),
        "Make the elastic tangent positive semi-definite before Newton "
        "solves with it: 'none' (exact Hessian); 'quadrature_point' (clamp "
        "the negative eigenvalues of the dim^2 x dim^2 tangent dP/dF, with "
        "the analytic eigensystem where the model has one); 'element' "
        "(clamp those of each assembled elastic cell matrix). Without "
        "projection, an indefinite Hessian triggers the fallback chain: "
        "projected Hessian, then H + w M with growing w, then -g.");
      prm.declare_entry("Regularization attempts",
                        "4",
                        Patterns::Integer(0, 20),
                        "Fallback: how many times to try H + w M (M the mass "
                        "matrix, w growing by 10 from 1e-3 |H|/|M|) before "
                        "taking the gradient direction.");
      prm.declare_entry("Armijo constant",
                        "1e-4",
                        Patterns::Double(0, 0.5),
                        "Sufficient decrease constant c of the backtracking "
                        "line search: E(x + a dx) <= E(x) + c a g.dx.");
      prm.declare_entry("Backtracking factor",
                        "0.5",
                        Patterns::Double(0.01, 0.99),
                        "Factor by which the line search shrinks the step.");
      prm.declare_entry("Maximum backtracking steps",
                        "40",
                        Patterns::Integer(1),
                        "Line-search reductions before the iteration fails.");
      prm.declare_entry("Iteration log",
                        "",
                        Patterns::Anything(),
                        "File name (in the output directory) of a CSV with "
                        "one row per Newton iteration; empty: none.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    {
      prm.declare_entry("Solver",
                        "klu",
                        Patterns::Selection("klu|mumps|cg|gmres"),
                        "Trilinos solver of the Newton systems: 'klu' "
                        "(Amesos KLU, sparse direct; gathers the matrix on "
                        "one rank), 'mumps' (Amesos MUMPS, parallel sparse "
                        "direct), 'cg' (AztecOO conjugate gradients: needs a "
                        "positive definite Hessian, so use it with a Hessian "
                        "projection or rely on the fallback chain), 'gmres' "
                        "(AztecOO GMRES(100)).");
      prm.declare_entry("Preconditioner",
                        "amg",
                        Patterns::Selection("amg|ilu|ic|ssor|jacobi"),
                        "Preconditioner of cg/gmres: 'amg' (Trilinos ML "
                        "smoothed aggregation with the rigid-body modes as "
                        "near-null space), 'ilu' / 'ic' (Ifpack incomplete "
                        "LU / Cholesky, per rank), 'ssor' (omega = 1.2), "
                        "'jacobi'.");
      prm.declare_entry("Relative tolerance",
                        "1e-8",
                        Patterns::Double(0, 1),
                        "cg/gmres stop at |b - A x| <= this * |b|.");
      prm.declare_entry("Maximum iterations",
                        "1000",
                        Patterns::Integer(1),
                        "cg/gmres iterations before the solve counts as "
                        "failed (Newton then falls back).");
      prm.declare_entry(
        "Forcing term",
        "fixed",
        Patterns::Selection("fixed|eisenstat_walker"),
        "Inexact Newton: 'fixed' uses Relative tolerance in every solve; "
        "'eisenstat_walker' ties it to the Newton residual (Eisenstat & "
        "Walker 1996, choice 2: eta_k = 0.9 (|g_k| / |g_k-1|)^2, safeguarded, "
        "in [Relative tolerance, 0.1]).");
      prm.declare_entry("AMG rebuild interval",
                        "1",
                        Patterns::Integer(1),
                        "Rebuild the AMG hierarchy every n-th Newton "
                        "iteration (counted over the whole run); in between, "
                        "the previous hierarchy preconditions the new "
                        "matrix.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Comparison");
    {
      prm.declare_entry(
        "Variants",
        "",
        Patterns::Anything(),
        "What `vbe compare` runs: variants separated by ';', each 'label: "
        "Subsection/Entry=value & Subsection/Entry=value ...' (the same "
        "paths as --set). Example: 'kinsol-ls: Nonlinear solver/Backend="
        "kinsol & Nonlinear solver/KINSOL/Strategy=linesearch'.");
      prm.declare_entry("Reference tolerance",
                        "1e-11",
                        Patterns::Double(0),
                        "The reference run is Newton with the scene's "
                        "convergence test at this tolerance.");
      prm.declare_entry("Reference time step divisor",
                        "1",
                        Patterns::Integer(1, 64),
                        "The reference uses Time step / this. Errors are "
                        "then measured at the times both runs share.");
      prm.declare_entry("Reference refinements",
                        "0",
                        Patterns::Integer(0, 4),
                        "Extra global refinements of the reference mesh.");
      prm.declare_entry("History step",
                        "1",
                        Patterns::Integer(0),
                        "Step whose gradient norm per iteration is plotted "
                        "for every variant.");
      prm.declare_entry("Directory",
                        "",
                        Patterns::Anything(),
                        "Where comparison.csv, comparison.md and "
                        "comparison.png go (the runs themselves write into "
                        "<Output/Directory>/comparison-runs/<label>); empty: "
                        "<Output/Directory>/comparison.");
    }
    prm.leave_subsection();

    prm.enter_subsection("Output");
    {
      prm.declare_entry("Directory",
                        "output",
                        Patterns::DirectoryName(),
                        "Output folder (relative to the working directory).");
      prm.declare_entry("Interval",
                        "1",
                        Patterns::Integer(0),
                        "Write a VTU every n-th step (0: only the first and "
                        "last).");
      prm.declare_entry("Probe points",
                        "",
                        Patterns::Anything(),
                        "Reference points whose displacement goes to "
                        "probes.csv: points separated by ';', coordinates by "
                        "','.");
      prm.declare_entry("Quiet",
                        "false",
                        Patterns::Bool(),
                        "No per-step screen output and no timing summary.");
    }
    prm.leave_subsection();
  }

  void
  Scene::parse_parameters(ParameterHandler &prm)
  {
    dimension = prm.get_integer("Dimension");
    const std::string dim_text = std::to_string(dimension);
    const std::string space_vars = dimension == 2 ? "x,y" : "x,y,z";
    const std::string space_time_vars = space_vars + ",t";

    prm.enter_subsection("Mesh");
    mesh.source              = prm.get("Source");
    mesh.generator_name      = prm.get("Generator");
    mesh.generator_arguments = prm.get("Generator arguments");
    mesh.file                = prm.get("File");
    mesh.global_refinements  = prm.get_integer("Global refinements");
    const std::string regions = prm.get("Material regions");
    prm.leave_subsection();
    mesh.material_regions.clear();
    for (const auto &region : dealii::Utilities::split_string_list(regions, ';'))
      {
        const auto parts = dealii::Utilities::split_string_list(region, ':');
        MeshParameters::MaterialRegion r;
        bool ok = parts.size() == 3;
        try
          {
            if (ok)
              {
                r.id    = dealii::Utilities::string_to_int(parts[0]);
                r.lower = parse_doubles(parts[1]);
                r.upper = parse_doubles(parts[2]);
                ok      = r.lower.size() == dimension &&
                     r.upper.size() == dimension && r.id <= 255;
              }
          }
        catch (const std::exception &)
          {
            ok = false;
          }
        if (!ok)
          throw InputError(file,
                           "Mesh/Material regions",
                           "'" + region + "' is not 'id : " + dim_text +
                             " numbers : " + dim_text + " numbers'");
        mesh.material_regions.push_back(r);
      }
    if (mesh.source == "file")
      {
        if (mesh.file.empty())
          throw InputError(file, "Mesh/File", "is empty but Source = file");
        std::filesystem::path path(mesh.file);
        if (path.is_relative())
          path = std::filesystem::path(file).parent_path() / path;
        if (!std::filesystem::is_regular_file(path))
          throw InputError(file,
                           "Mesh/File",
                           "mesh file '" + path.string() + "' does not exist");
        mesh.file = path.string();
      }

    prm.enter_subsection("Discretization");
    discretization.fe_degree         = prm.get_integer("Finite element degree");
    discretization.quadrature_points = prm.get_integer("Quadrature points");
    discretization.lumped_mass       = prm.get_bool("Lumped mass");
    prm.leave_subsection();

    prm.enter_subsection("Materials");
    materials.clear();
    for (const auto id :
         parse_ids<dealii::types::material_id>(prm.get("Material ids")))
      {
        const std::string section = "Material " + std::to_string(id);
        prm.enter_subsection(section);
        MaterialParameters m;
        m.id                       = id;
        m.model                    = prm.get("Model");
        m.constants.youngs_modulus = prm.get_double("Young's modulus");
        m.constants.poissons_ratio = prm.get_double("Poisson's ratio");
        m.constants.density        = prm.get_double("Density");
        prm.leave_subsection();
        const std::string where = "Materials/" + section;
        if (!(m.constants.youngs_modulus > 0))
          throw InputError(file, where + "/Young's modulus", "must be positive");
        if (!(m.constants.poissons_ratio < 0.5) ||
            !(m.constants.poissons_ratio > -1.0))
          throw InputError(file,
                           where + "/Poisson's ratio",
                           "must lie in (-1, 0.5) (got " +
                             std::to_string(m.constants.poissons_ratio) +
                             ")");
        if (!(m.constants.density > 0))
          throw InputError(file, where + "/Density", "must be positive");
        materials.push_back(m);
      }
    prm.leave_subsection();

    prm.enter_subsection("Boundary conditions");
    boundary.clamped_ids =
      parse_ids<dealii::types::boundary_id>(prm.get("Clamped boundary ids"));
    boundary.prescribed_ids =
      parse_ids<dealii::types::boundary_id>(prm.get("Prescribed boundary ids"));
    boundary.prescribed_displacement = prm.get("Prescribed displacement");
    prm.leave_subsection();
    for (const auto id : boundary.prescribed_ids)
      for (const auto c : boundary.clamped_ids)
        if (id == c)
          throw InputError(file,
                           "Boundary conditions/Prescribed boundary ids",
                           "boundary id " + std::to_string(id) +
                             " is also clamped");

    prm.enter_subsection("Loads");
    loads.gravity = parse_doubles(prm.get("Gravity"));
    prm.leave_subsection();
    if (loads.gravity.size() != dimension)
      throw InputError(file,
                       "Loads/Gravity",
                       "needs " + dim_text + " components (got " +
                         std::to_string(loads.gravity.size()) + ")");

    prm.enter_subsection("Initial conditions");
    initial.displacement = prm.get("Initial displacement");
    initial.velocity     = prm.get("Initial velocity");
    prm.leave_subsection();

    prm.enter_subsection("Time");
    time.quasi_static      = prm.get_bool("Quasi-static");
    time.time_step         = prm.get_double("Time step");
    time.end_time          = prm.get_double("End time");
    time.minimum_time_step = prm.get_double("Minimum time step");
    time.growth_factor     = prm.get_double("Time step growth factor");
    prm.leave_subsection();
    if (!(time.time_step > 0))
      throw InputError(file,
                       "Time/Time step",
                       "must be positive (got " +
                         std::to_string(time.time_step) + ")");
    if (!(time.end_time > 0))
      throw InputError(file, "Time/End time", "must be positive");
    if (!(time.minimum_time_step > 0) ||
        time.minimum_time_step > time.time_step)
      throw InputError(file,
                       "Time/Minimum time step",
                       "must be positive and not larger than Time step");

    prm.enter_subsection("Nonlinear solver");
    nonlinear.backend            = prm.get("Backend");
    nonlinear.convergence_test   = prm.get("Convergence test");
    nonlinear.tolerance          = prm.get_double("Tolerance");
    nonlinear.absolute_tolerance = prm.get_double("Absolute tolerance");
    nonlinear.max_iterations     = prm.get_integer("Maximum iterations");
    nonlinear.initial_guess      = prm.get("Initial guess");
    nonlinear.hessian_projection = prm.get("Hessian projection");
    nonlinear.armijo_constant    = prm.get_double("Armijo constant");
    nonlinear.backtracking_factor = prm.get_double("Backtracking factor");
    nonlinear.max_backtracking_steps =
      prm.get_integer("Maximum backtracking steps");
    nonlinear.iteration_log = prm.get("Iteration log");
    nonlinear.regularization_attempts =
      prm.get_integer("Regularization attempts");
    prm.enter_subsection("KINSOL");
    nonlinear.kinsol.strategy            = prm.get("Strategy");
    nonlinear.kinsol.anderson_subspace   = prm.get_integer("Anderson subspace size");
    nonlinear.kinsol.maximum_setup_calls = prm.get_integer("Maximum setup calls");
    nonlinear.kinsol.function_tolerance  = prm.get_double("Function tolerance");
    nonlinear.kinsol.step_tolerance      = prm.get_double("Step tolerance");
    nonlinear.kinsol.maximum_newton_step = prm.get_double("Maximum Newton step");
    nonlinear.kinsol.physical_scaling    = prm.get_bool("Physical scaling");
    nonlinear.kinsol.maximum_beta_failures =
      prm.get_integer("Maximum beta failures");
    prm.leave_subsection();
    prm.leave_subsection();

    prm.enter_subsection("Linear solver");
    linear.solver               = prm.get("Solver");
    linear.preconditioner       = prm.get("Preconditioner");
    linear.relative_tolerance   = prm.get_double("Relative tolerance");
    linear.max_iterations       = prm.get_integer("Maximum iterations");
    linear.forcing_term         = prm.get("Forcing term");
    linear.amg_rebuild_interval = prm.get_integer("AMG rebuild interval");
    prm.leave_subsection();

    prm.enter_subsection("Comparison");
    comparison.variants.clear();
    for (const auto &v :
         dealii::Utilities::split_string_list(prm.get("Variants"), ';'))
      {
        try
          {
            comparison.variants.push_back(ComparisonParameters::parse_variant(v));
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, "Comparison/Variants", e.what());
          }
      }
    comparison.reference_tolerance = prm.get_double("Reference tolerance");
    comparison.reference_time_step_divisor =
      prm.get_integer("Reference time step divisor");
    comparison.reference_refinements = prm.get_integer("Reference refinements");
    comparison.history_step          = prm.get_integer("History step");
    comparison.directory             = prm.get("Directory");
    prm.leave_subsection();

    prm.enter_subsection("Output");
    output.directory = prm.get("Directory");
    output.interval  = prm.get_integer("Interval");
    output.quiet     = prm.get_bool("Quiet");
    output.probe_points.clear();
    for (const auto &p :
         dealii::Utilities::split_string_list(prm.get("Probe points"), ';'))
      {
        std::vector<double> coordinates;
        try
          {
            coordinates = parse_doubles(p);
          }
        catch (const std::exception &e)
          {
            throw InputError(file,
                             "Output/Probe points",
                             "'" + p + "' is not a list of numbers");
          }
        if (coordinates.size() != dimension)
          throw InputError(file,
                           "Output/Probe points",
                           "point '" + p + "' needs " + dim_text +
                             " coordinates");
        output.probe_points.push_back(coordinates);
      }
    prm.leave_subsection();
    if (output.directory.empty())
      throw InputError(file, "Output/Directory", "is empty");

    // Function expressions are checked now, so that a run never starts on
    // an expression it cannot evaluate.
    const auto check = [&](const std::string &entry, const std::string &expr,
                           const std::string &vars) {
      if (dimension == 2)
        check_function<2>(file, entry, expr, vars);
      else
        check_function<3>(file, entry, expr, vars);
    };
    check("Boundary conditions/Prescribed displacement",
          boundary.prescribed_displacement,
          space_time_vars);
    check("Initial conditions/Initial displacement",
          initial.displacement,
          space_vars);
    check("Initial conditions/Initial velocity", initial.velocity, space_vars);
  }

  namespace
  {
    // Applies "A/B/Entry=value" to a parsed ParameterHandler.
    void
    apply_override(ParameterHandler  &prm,
                   const std::string &file_name,
                   const std::string &assignment)
    {
      const auto equal = assignment.find('=');
      if (equal == std::string::npos)
        throw InputError(file_name,
                         "--set " + assignment,
                         "expected Subsection/Entry=value");
      auto path = dealii::Utilities::split_string_list(
        assignment.substr(0, equal), '/');
      const std::string value =
        dealii::Utilities::trim(assignment.substr(equal + 1));
      const std::string entry = path.back();
      path.pop_back();
      unsigned int depth = 0;
      try
        {
          for (const auto &section : path)
            {
              prm.enter_subsection(section);
              ++depth;
            }
          prm.set(entry, value);
        }
      catch (const std::exception &e)
        {
          for (; depth > 0; --depth)
            prm.leave_subsection();
          throw InputError(file_name,
                           "--set " + assignment,
                           exception_message(e));
        }
      for (; depth > 0; --depth)
        prm.leave_subsection();
    }
  } // namespace

  Scene
  Scene::from_file(const std::string              &file_name,
                   const std::vector<std::string> &overrides)
  {
    Scene scene;
    scene.file = file_name;
    {
      std::ifstream in(file_name);
      if (!in)
        throw InputError(file_name, "", "cannot open the scene file");
      std::ostringstream contents;
      contents << in.rdbuf();
      scene.text = contents.str();
    }

    try
      {
        // Pass 1: which material subsections exist. Unknown entries are
        // skipped here and caught by the strict second pass.
        std::vector<unsigned int> ids;
        {
          ParameterHandler prm;
          declare_parameters(prm, {});
          prm.parse_input(file_name, "", true);
          for (const auto &o : overrides)
            if (o.rfind("Materials/Material ids", 0) == 0 ||
                o.rfind("Dimension", 0) == 0)
              apply_override(prm, file_name, o);
          prm.enter_subsection("Materials");
          for (const int i : dealii::Utilities::string_to_int(
                 dealii::Utilities::split_string_list(prm.get("Material ids"),
                                                      ',')))
            ids.push_back(i);
          prm.leave_subsection();
          std::set<unsigned int> unique(ids.begin(), ids.end());
          if (unique.size() != ids.size())
            throw InputError(file_name,
                             "Materials/Material ids",
                             "lists an id twice");
        }
        // Pass 2: strict.
        ParameterHandler prm;
        declare_parameters(prm, ids);
        prm.parse_input(file_name, "", false);
        for (const auto &o : overrides)
          apply_override(prm, file_name, o);
        scene.parse_parameters(prm);
        if (!overrides.empty())
          {
            // The copy in the output folder must reproduce the run.
            std::ostringstream effective;
            effective << "# " << file_name << " with";
            for (const auto &o : overrides)
              effective << " --set '" << o << "'";
            effective << "\n";
            prm.print_parameters(effective, ParameterHandler::ShortPRM);
            scene.text = effective.str();
          }
      }
    catch (const InputError &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        throw InputError(file_name, "", exception_message(e));
      }
    return scene;
  }

  const MaterialParameters &
  Scene::material(const dealii::types::material_id id) const
  {
    for (const auto &m : materials)
      if (m.id == id)
        return m;
    throw InputError(file,
                     "Materials/Material ids",
                     "the mesh has cells of material id " +
                       std::to_string(id) + ", which is not listed");
  }

  namespace
  {
    // ParameterHandler stores names with every character other than
    // [a-zA-Z0-9] written as '_' and two hex digits; this undoes that.
    std::string
    demangle(const std::string &s)
    {
      std::string out;
      for (std::size_t i = 0; i < s.size(); ++i)
        if (s[i] == '_' && i + 2 < s.size() + 0 && i + 2 <= s.size() - 1)
          {
            out += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
          }
        else
          out += s[i];
      return out;
    }

    // Walks the JSON form of a ParameterHandler and writes markdown.
    void
    write_markdown(const boost::property_tree::ptree &tree,
                   const std::string                 &path,
                   std::ostream                      &out)
    {
      // Entries first, then subsections, as a reader expects.
      for (const auto &[key, node] : tree)
        if (node.get_optional<std::string>("value"))
          {
            const std::string name = demangle(key);
            out << "- **" << name << "** = `"
                << node.get<std::string>("default_value") << "`  \n"
                << "  " << node.get<std::string>("documentation") << "  \n"
                << "  *Pattern:* `"
                << node.get<std::string>("pattern_description") << "`\n";
          }
      for (const auto &[key, node] : tree)
        if (!node.get_optional<std::string>("value"))
          {
            const std::string name = demangle(key);
            const std::string sub  = path.empty() ? name : path + " / " + name;
            out << "\n## " << sub << "\n\n";
            write_markdown(node, sub, out);
          }
    }
  } // namespace

  std::string
  parameter_reference_markdown()
  {
    ParameterHandler prm;
    Scene::declare_parameters(prm, {0});
    std::ostringstream json;
    prm.print_parameters(json, ParameterHandler::JSON);
    boost::property_tree::ptree tree;
    std::istringstream          in(json.str());
    boost::property_tree::read_json(in, tree);

    std::ostringstream out;
    out << "# vbe parameter reference\n\n"
        << "Generated by `vbe parameters --markdown`; do not edit by hand.\n"
        << "A scene file sets these entries with `set Entry = value` inside\n"
        << "`subsection Name ... end` blocks. Every material id listed in\n"
        << "`Materials / Material ids` has its own `Material <id>` "
           "subsection;\nonly `Material 0` is shown here.\n\n";
    write_markdown(tree, "", out);
    return out.str();
  }

  std::string
  parameter_reference_text()
  {
    ParameterHandler prm;
    Scene::declare_parameters(prm, {0});
    std::ostringstream out;
    prm.print_parameters(out, ParameterHandler::Text);
    return out.str();
  }
} // namespace vbe
