#include <vbe/experiment/scene_summary.h>

#include <deal.II/base/utilities.h>

#include <iomanip>
#include <sstream>

namespace vbe
{
  namespace
  {
    std::string
    number(const double v)
    {
      std::ostringstream s;
      s << v;
      return s.str();
    }

    // "(0, 0, -9.81)" of numbers, "(x; 2*t)" of ';'-separated expressions.
    std::string
    vector_text(const std::vector<double> &v)
    {
      std::string text = "(";
      for (std::size_t i = 0; i < v.size(); ++i)
        text += (i ? ", " : "") + number(v[i]);
      return text + ")";
    }

    std::string
    expressions_text(const std::string &expressions)
    {
      std::string text = "(";
      const auto  parts =
        dealii::Utilities::split_string_list(expressions, ';');
      for (std::size_t i = 0; i < parts.size(); ++i)
        text += (i ? "; " : "") + parts[i];
      return text + ")";
    }

    template <typename Id>
    std::string
    ids_text(const std::vector<Id> &ids)
    {
      std::string text;
      for (std::size_t i = 0; i < ids.size(); ++i)
        text += (i ? ", " : "") + std::to_string(ids[i]);
      return text;
    }

    std::string
    obstacle_text(const ContactParameters::Obstacle &o)
    {
      using Kind = ContactParameters::Obstacle::Kind;
      if (o.kind == Kind::plane)
        return "plane n = " + vector_text(o.normal) +
               ", n . x >= " + o.expressions;
      return "sphere centre " + expressions_text(o.expressions) +
             ", radius " + number(o.radius) + " m";
    }

    std::vector<std::string>
    contact_lines(const ContactParameters &c)
    {
      std::string against;
      for (std::size_t i = 0; i < c.obstacles.size(); ++i)
        against += (i ? "; " : "") + obstacle_text(c.obstacles[i]);
      if (c.between_surfaces())
        against += std::string(against.empty() ? "" : "; ") +
                   (c.self_contact ? "other bodies and itself (self contact)" :
                                     "other bodies");
      std::vector<std::string> lines = {
        "contact: IPC barrier against " + against + "; on " +
        (c.boundary_ids.empty() ? std::string("the whole surface") :
                                  "boundary ids " + ids_text(c.boundary_ids)) +
        ", d_hat " +
        (c.barrier_distance > 0 ? number(c.barrier_distance) + " m" :
                                  std::string("1e-3 x body diagonal")) +
        ", kappa " +
        (c.barrier_stiffness > 0 ? number(c.barrier_stiffness) + " Pa/m" :
                                   std::string("automatic")) +
        (c.adaptive_stiffness ? " (adaptive)" : "")};
      if (c.friction_coefficient > 0)
        lines.push_back("friction: mu = " + number(c.friction_coefficient) +
                        ", sticking below " + number(c.friction_velocity) +
                        " m/s");
      return lines;
    }

    std::vector<std::string>
    load_lines(const LoadParameters &loads)
    {
      std::vector<std::string> lines;
      lines.push_back(loads.has_gravity() ?
                        "gravity: g = " + vector_text(loads.gravity) +
                          " m/s^2" :
                        std::string("gravity: none (Loads/Gravity is zero)"));
      if (loads.has_body_force())
        lines.push_back("body force: b = " +
                        expressions_text(loads.body_force) + " N/m^3");
      if (!loads.traction.boundary_ids.empty())
        lines.push_back("traction on boundary ids " +
                        ids_text(loads.traction.boundary_ids) + ": t = " +
                        expressions_text(loads.traction.expressions) +
                        " N/m^2");
      if (!loads.pressure.boundary_ids.empty())
        lines.push_back("pressure on boundary ids " +
                        ids_text(loads.pressure.boundary_ids) +
                        ": p = " + loads.pressure.expressions + " N/m^2");
      return lines;
    }

    std::string
    constraint_line(const BoundaryParameters &b)
    {
      std::string line = "constraints: ";
      if (b.clamped_ids.empty() && b.prescribed_ids.empty())
        return line + "none (a free body)";
      if (!b.clamped_ids.empty())
        line += "clamped boundary ids " + ids_text(b.clamped_ids);
      if (!b.prescribed_ids.empty())
        line += std::string(b.clamped_ids.empty() ? "" : "; ") +
                "prescribed on boundary ids " + ids_text(b.prescribed_ids) +
                ": u = " + expressions_text(b.prescribed_displacement) + " m";
      return line;
    }
  } // namespace

  std::vector<std::string>
  energy_term_lines(const Scene &scene)
  {
    std::vector<std::string> lines;
    for (const auto &m : scene.materials)
      lines.push_back("elastic, material " + std::to_string(m.id) + ": " +
                      m.model + ", E = " +
                      number(m.constants.youngs_modulus) + " Pa, nu = " +
                      number(m.constants.poissons_ratio) + ", density " +
                      number(m.constants.density) + " kg/m^3");
    lines.push_back(
      scene.time.quasi_static ?
        std::string("inertia: none (quasi-static, steps of ") +
          number(scene.time.time_step) + " in load time)" :
        "inertia: 1/(2 h^2) |y - x_tilde|_M^2 of " + scene.time.integrator +
          (scene.time.adaptive ?
             ", adaptive dt from " + number(scene.time.time_step) +
               " s, error tolerance " + number(scene.time.error_tolerance) +
               " m" :
             ", dt = " + number(scene.time.time_step) + " s") +
          ", " + (scene.discretization.lumped_mass ? "lumped" : "consistent") +
          " mass");
    for (const auto &l : load_lines(scene.loads))
      lines.push_back(l);
    if (scene.contact.has_obstacles() || scene.contact.between_surfaces())
      for (const auto &l : contact_lines(scene.contact))
        lines.push_back(l);
    lines.push_back(constraint_line(scene.boundary));
    return lines;
  }
  template <int dim>
  std::string
  mesh_line(const Discretization<dim> &disc)
  {
    const double       volume = disc.reference_volume();
    std::ostringstream line;
    line << "mesh: " << disc.triangulation.n_global_active_cells()
         << " cells, " << disc.dof_handler.n_dofs() << " dofs, "
         << (disc.mapping_degree() > 1 ?
               "curved cells (mapping of degree " +
                 std::to_string(disc.mapping_degree()) + ")" :
               std::string("straight-sided cells"))
         << ", " << (dim == 2 ? "area " : "volume ") << std::setprecision(15)
         << volume << (dim == 2 ? " m^2" : " m^3");
    return line.str();
  }

  template std::string
  mesh_line<2>(const Discretization<2> &);
  template std::string
  mesh_line<3>(const Discretization<3> &);
} // namespace vbe
