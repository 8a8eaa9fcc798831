#pragma once

#include <vbe/experiment/scene.h>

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
} // namespace vbe
