#include <vbe/energy/contact_parameters.h>

#include <deal.II/base/utilities.h>

#include <cmath>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    std::string
    trimmed(const std::string &text)
    {
      const auto first = text.find_first_not_of(" \t");
      const auto last  = text.find_last_not_of(" \t");
      return first == std::string::npos ? "" :
                                          text.substr(first, last - first + 1);
    }

    // "kind: A | B" of one obstacle.
    ContactParameters::Obstacle
    parse_obstacle(const std::string &text, const ParseContext &context)
    {
      const std::string entry = "Contact/Obstacles";
      const auto        colon = text.find(':');
      const auto        bar   = text.find('|');
      if (colon == std::string::npos || bar == std::string::npos || bar < colon)
        context.fail(entry, "'" + text +
                              "' is not 'plane: n | offset' or "
                              "'sphere: centre | radius'");
      const std::string kind   = trimmed(text.substr(0, colon));
      const std::string first  = trimmed(text.substr(colon + 1, bar - colon - 1));
      const std::string second = trimmed(text.substr(bar + 1));
      const auto        parts  = dealii::Utilities::split_string_list(first, ',');
      ContactParameters::Obstacle o;
      if (parts.size() != context.dimension)
        context.fail(entry, "'" + text + "' needs " +
                              std::to_string(context.dimension) +
                              " components before '|'");
      if (kind == "plane")
        {
          o.kind = ContactParameters::Obstacle::Kind::plane;
          try
            {
              o.normal = parse_doubles(first);
            }
          catch (const std::exception &)
            {
              context.fail(entry, "the normal of '" + text +
                                    "' must be numbers");
            }
          double length = 0;
          for (const double n : o.normal)
            length += n * n;
          length = std::sqrt(length);
          if (!(length > 0) || !std::isfinite(length))
            context.fail(entry, "the normal of '" + text + "' is zero");
          for (double &n : o.normal)
            n /= length;
          o.expressions = second;
          o.moves       = mentions_time(second);
        }
      else if (kind == "sphere")
        {
          o.kind = ContactParameters::Obstacle::Kind::sphere;
          for (std::size_t i = 0; i < parts.size(); ++i)
            o.expressions += (i ? ";" : "") + parts[i];
          char *end = nullptr;
          o.radius  = std::strtod(second.c_str(), &end);
          if (end == second.c_str() || *end != '\0' || !(o.radius > 0) ||
              !std::isfinite(o.radius))
            context.fail(entry, "the radius of '" + text +
                                  "' must be a positive number");
          o.moves = mentions_time(first);
        }
      else
        context.fail(entry, "unknown obstacle '" + kind +
                              "' (known: plane, sphere)");
      return o;
    }
  } // namespace

  bool
  ContactParameters::moving() const
  {
    for (const auto &o : obstacles)
      if (o.moves)
        return true;
    return false;
  }

  void
  ContactParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Contact", [&]() {
      prm.declare_entry(
        "Obstacles",
        "",
        Patterns::Anything(),
        "Rigid obstacles the body never penetrates, separated by ';': "
        "'plane: n_x, n_y[, n_z] | offset' keeps n . x >= offset (n: numbers, "
        "normalized; offset: an expression in t, so the plane may move), "
        "'sphere: c_x, c_y[, c_z] | r' keeps |x - c| >= r (c: expressions in "
        "t; r: a number). Empty: the scene has no contact term. Contact is "
        "the IPC log barrier on the distance of the surface nodes "
        "(doc/contact.md).");
      prm.declare_entry("Between bodies",
                        "false",
                        Patterns::Bool(),
                        "Contact between the bodies of the mesh (its "
                        "connected parts, e.g. the disconnected volumes of "
                        "a gmsh file or the entries of Mesh/Bodies): IPC's "
                        "barrier on the point-triangle and edge-edge "
                        "distances of their surfaces (2D: point-segment), "
                        "with a line search that never steps through a "
                        "surface (doc/contact.md).");
      prm.declare_entry("Self contact",
                        "false",
                        Patterns::Bool(),
                        "Contact also between the surface primitives of one "
                        "body that share no vertex (a mat that folds onto "
                        "itself); implies Between bodies.");
      prm.declare_entry("Boundary ids",
                        "",
                        Patterns::List(Patterns::Integer(0, 255)),
                        "Boundary ids of the surface that may touch (the "
                        "obstacles, other bodies, itself); empty: the whole "
                        "surface.");
      prm.declare_entry("Barrier distance",
                        "0",
                        Patterns::Double(0),
                        "d_hat in m: the barrier acts where a node is closer "
                        "than this to an obstacle. 0: 1e-3 of the diagonal "
                        "of the body's bounding box (as in IPC).");
      prm.declare_entry("Barrier stiffness",
                        "0",
                        Patterns::Double(0),
                        "kappa in Pa/m, the barrier's scale. 0: automatic, "
                        "the largest Young's modulus over the mean size of "
                        "the contact faces (node stiffness like the "
                        "elements' under it).");
      prm.declare_entry("Friction coefficient",
                        "0",
                        Patterns::Double(0),
                        "Coulomb friction coefficient mu between the body "
                        "and the obstacles, and with Between bodies or Self "
                        "contact also between surface primitives (0: "
                        "frictionless). IPC's lagged model: the normal "
                        "force and the tangent plane of each contact node "
                        "(obstacles) or each pair closer than d_hat "
                        "(point-triangle, edge-edge; 2D: point-segment) "
                        "are taken from x_n, and the friction potential "
                        "mu lambda f0(|u_t|) of the slip u_t (of the pair's "
                        "closest points) is smoothed below a slip of "
                        "eps_v dt.");
      prm.declare_entry("Friction velocity",
                        "1e-3",
                        Patterns::Double(0),
                        "eps_v in m/s: slip velocities below it count as "
                        "sticking (the smoothing of the friction law); a "
                        "sticking body creeps at most at this speed.");
      prm.declare_entry("Adaptive stiffness",
                        "true",
                        Patterns::Bool(),
                        "Double kappa after a step whose smallest distance "
                        "fell below d_hat / 10 and is still falling (as "
                        "IPC does), up to 2^10 times its start: keeps the "
                        "gap from collapsing under a growing load.");
    });
  }

  void
  ContactParameters::parse_parameters(dealii::ParameterHandler &prm,
                                      const ParseContext       &context)
  {
    std::string text;
    in_subsection(prm, "Contact", [&]() {
      text         = prm.get("Obstacles");
      boundary_ids = parse_ids<dealii::types::boundary_id>(prm.get("Boundary ids"));
      barrier_distance   = prm.get_double("Barrier distance");
      barrier_stiffness  = prm.get_double("Barrier stiffness");
      adaptive_stiffness = prm.get_bool("Adaptive stiffness");
      friction_coefficient = prm.get_double("Friction coefficient");
      friction_velocity    = prm.get_double("Friction velocity");
      self_contact         = prm.get_bool("Self contact");
      between_bodies       = prm.get_bool("Between bodies") || self_contact;
    });
    if (friction_coefficient > 0 && !(friction_velocity > 0))
      context.fail("Contact/Friction velocity",
                   "must be positive when there is friction");
    obstacles.clear();
    for (const auto &o : dealii::Utilities::split_string_list(text, ';'))
      if (!trimmed(o).empty())
        obstacles.push_back(parse_obstacle(o, context));
  }

  void
  ContactParameters::check_expressions(const ParseContext &context) const
  {
    for (const auto &o : obstacles)
      vbe::check_expressions(context, "Contact/Obstacles", o.expressions,
                             context.space_time_variables(),
                             o.kind == Obstacle::Kind::plane ? 1 : 0);
  }
} // namespace vbe
