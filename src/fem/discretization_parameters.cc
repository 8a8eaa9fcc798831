#include <vbe/fem/discretization_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  DiscretizationParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Discretization", [&]() {
      prm.declare_entry("Finite element degree",
                        "1",
                        Patterns::Integer(1, 4),
                        "Polynomial degree p of the displacement element: "
                        "FE_Q(p)^dim on quadrilaterals/hexahedra, "
                        "FE_SimplexP(p)^dim (p = 1 or 2) on "
                        "triangles/tetrahedra.");
      prm.declare_entry(
        "Quadrature points",
        "0",
        Patterns::Integer(0, 8),
        "Gauss points per direction; 0 means p+1. Fewer than p+1 makes the "
        "tangent rank deficient (hourglass modes). On simplices n selects "
        "QGaussSimplex(n) (n <= 4), exact to the same degree 2n-1.");
      prm.declare_entry(
        "Geometry",
        "curved",
        Patterns::Selection("curved|straight"),
        "curved: cells follow the mesh's curved manifolds (the spheres, "
        "cylinders and tori of the generators, and their interior "
        "transfinite interpolation) through an isoparametric mapping "
        "MappingQ(p) of the element's degree p, so a Q2 ball is a ball, "
        "not a polyhedron; on meshes without curved manifolds, and for "
        "p = 1, this is the straight-sided MappingQ1. straight: MappingQ1 "
        "always (refined vertices still lie on the manifolds).");
      prm.declare_entry("Lumped mass",
                        "false",
                        Patterns::Bool(),
                        "Use the row-sum lumped mass matrix instead of the "
                        "consistent one in the inertia term (not for P2 "
                        "simplices, whose vertex row sums are not positive).");
      prm.declare_entry("Assembly threads",
                        "0",
                        Patterns::Integer(0, 1024),
                        "Threads per MPI rank for the passes over the cells "
                        "(value, gradient, Hessian, feasible step); 0: the "
                        "cores of the node divided by the ranks on it, so "
                        "that ranks x threads never oversubscribes. Cells "
                        "are summed in order, so results agree to round-off "
                        "for any thread count.");
      prm.declare_entry(
        "Memory limit",
        "0",
        Patterns::Double(0),
        "GiB each MPI rank may use. Before the mesh is refined, vbe "
        "estimates the memory of the scene (cells, dofs, matrix couplings, "
        "a direct solver's fill; doc/reliability.md) and refuses a scene "
        "above the limit with a one-line error. 0: the machine's available "
        "memory (MemAvailable) divided by the ranks on the node.");
    });
  }

  void
  DiscretizationParameters::parse_parameters(dealii::ParameterHandler &prm,
                                             const ParseContext &)
  {
    in_subsection(prm, "Discretization", [&]() {
      fe_degree         = prm.get_integer("Finite element degree");
      quadrature_points = prm.get_integer("Quadrature points");
      lumped_mass       = prm.get_bool("Lumped mass");
      curved_geometry   = prm.get("Geometry") == "curved";
      assembly_threads  = prm.get_integer("Assembly threads");
      memory_limit_gib  = prm.get_double("Memory limit");
    });
  }

  void
  BoundaryParameters::declare_parameters(dealii::ParameterHandler &prm,
                                         const unsigned int        dimension)
  {
    in_subsection(prm, "Boundary conditions", [&]() {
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
        zero_expressions(dimension),
        Patterns::Anything(),
        "Displacement u(x, t) on the prescribed boundary ids: dim expressions "
        "separated by ';' in the reference coordinates x, y (, z) and time "
        "t (muparser syntax; pi is defined). Default: zero in the scene's "
        "dimension.");
    });
  }

  void
  BoundaryParameters::parse_parameters(dealii::ParameterHandler &prm,
                                       const ParseContext       &context)
  {
    in_subsection(prm, "Boundary conditions", [&]() {
      clamped_ids =
        parse_ids<dealii::types::boundary_id>(prm.get("Clamped boundary ids"));
      prescribed_ids = parse_ids<dealii::types::boundary_id>(
        prm.get("Prescribed boundary ids"));
      prescribed_displacement = prm.get("Prescribed displacement");
    });
    for (const auto id : prescribed_ids)
      for (const auto c : clamped_ids)
        if (id == c)
          context.fail("Boundary conditions/Prescribed boundary ids",
                       "boundary id " + std::to_string(id) +
                         " is also clamped");
  }

  void
  BoundaryParameters::check_expressions(const ParseContext &context) const
  {
    vbe::check_expressions(context,
                           "Boundary conditions/Prescribed displacement",
                           prescribed_displacement,
                           context.space_time_variables());
  }
} // namespace vbe
