#pragma once

// Two bodies' contact surface for the contact unit tests: the surface of a
// Q1 box of box_scene.h (3D: 1 x 0.5 x 0.4 in 2 x 1 x 1 cells; 2D: 1 x 0.5
// in 3 x 2) and a copy of it shifted by a vector, as one surface of two
// components.

#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>
#include <vbe/fem/discretization.h>

#include "box_scene.h"

#include <algorithm>

namespace vbe_test
{
  template <int dim>
  inline vbe::ContactSurface<dim>
  two_box_surfaces(const dealii::Tensor<1, dim> &shift)
  {
    vbe::Scene s = vbe_test::neo_hookean_box(
      dim, 1,
      dim == 2 ? "3, 2 : 0, 0 : 1, 0.5 : true" :
                 "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    const vbe::Discretization<dim> disc(vbe::discretization_settings(s),
                                        MPI_COMM_WORLD);
    const auto one  = vbe::extract_contact_surface(disc, {});
    auto       both = one;
    const auto n    = static_cast<unsigned int>(one.vertices.size());
    for (auto v : one.vertices)
      {
        v.X += shift;
        both.vertices.push_back(v);
      }
    for (auto f : one.faces)
      {
        for (auto &k : f)
          k += n;
        both.faces.push_back(f);
      }
    for (auto e : one.edges)
      both.edges.push_back({e[0] + n, e[1] + n});
    both.component.assign(2 * n, 0);
    std::fill(both.component.begin() + n, both.component.end(), 1u);
    both.n_components = 2;
    return both;
  }
} // namespace vbe_test
