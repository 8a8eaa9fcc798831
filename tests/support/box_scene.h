#pragma once

// The unit tests' scene: a Neo-Hookean box (E = 1e6, nu = 0.3,
// rho = 1000) from subdivided_hyper_rectangle, clamped at boundary id 0
// (x = 0), no loads.

#include <vbe/experiment/scene.h>

#include <string>

namespace vbe_test
{
  inline vbe::Scene
  neo_hookean_box(const unsigned int dim,
                  const unsigned int degree,
                  const std::string &generator_arguments)
  {
    vbe::Scene s;
    s.file                     = "unit-test";
    s.dimension                = dim;
    s.mesh.source              = "generator";
    s.mesh.generator_name      = "subdivided_hyper_rectangle";
    s.mesh.generator_arguments = generator_arguments;
    s.discretization.fe_degree = degree;
    vbe::MaterialParameters m;
    m.model                    = "neo_hookean";
    m.constants.youngs_modulus = 1e6;
    m.constants.poissons_ratio = 0.3;
    m.constants.density        = 1000;
    s.materials                = {m};
    s.boundary.clamped_ids     = {0};
    return s;
  }
} // namespace vbe_test
