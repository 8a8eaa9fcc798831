#pragma once

#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>

#include <string>
#include <vector>

namespace vbe
{
  /**
   * What @p scene models, one line per term of E_n (elastic model per
   * material id, inertia with dt, gravity, each load with its boundary
   * ids, contact and friction) and one for the constraints. Gravity is
   * listed also when it is off: a missing load is as much a part of the
   * model as a present one. Printed by `vbe run` and `vbe validate`.
   */
  std::vector<std::string>
  energy_term_lines(const Scene &scene);

  /**
   * The mesh in one line: cells, dofs, the geometry's mapping (straight or
   * curved of degree p) and the volume the cells integrate to, which is
   * what the mass and gravity see. Printed by `vbe run` and `vbe
   * validate`; collective.
   */
  template <int dim>
  std::string
  mesh_line(const Discretization<dim> &disc);
} // namespace vbe
