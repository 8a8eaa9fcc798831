#pragma once

// A cantilever (clamped at x = 0) with every cell term of E_n (Neo-Hookean
// elasticity, consistent inertia, gravity) at a random deformation: the
// fixture of the threaded-assembly unit test and of the cell-pass
// benchmark (bench/assembly), which measure the same passes.

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include <deal.II/base/mpi.h>

#include <map>
#include <memory>
#include <random>
#include <string>

namespace vbe_test
{
  /** Which cantilever and which random state. */
  struct CantileverShape
  {
    unsigned int degree = 1;
    unsigned int cells_along  = 15; // x
    unsigned int cells_across = 3;  // y and z
    double       length = 1.0, width = 0.2;
    /** u, the direction d and the predictor chi are uniform in
     * [-amplitude, amplitude] from this seed (d zero where constrained). */
    unsigned int seed      = 1;
    double       amplitude = 1e-3;
  };

  struct DeformedCantilever
  {
    explicit DeformedCantilever(const CantileverShape &shape)
      : scene(make_scene(shape))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      using namespace vbe;
      const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
      potential.add_term(std::make_shared<ElasticTerm<3>>(
        std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>{
          {0, create_material<3>("neo_hookean", scene.materials[0].constants)}}));
      auto inertia = std::make_shared<InertiaTerm<3>>(disc, rho, false);
      VectorType chi;
      for (VectorType *v : {&u, &direction, &chi})
        disc.reinit_vector(*v);
      std::mt19937                           rng(shape.seed);
      std::uniform_real_distribution<double> uniform(-shape.amplitude,
                                                     shape.amplitude);
      for (VectorType *v : {&u, &direction, &chi})
        {
          for (const auto i : v->locally_owned_elements())
            (*v)[i] = uniform(rng);
          v->compress(dealii::VectorOperation::insert);
        }
      disc.apply_boundary_values(0.0, u);
      disc.homogeneous_constraints.set_zero(direction);
      inertia->set_step(0.01, chi);
      potential.add_term(inertia);
      potential.add_term(std::make_shared<GravityTerm<3>>(
        dealii::Tensor<1, 3>({0, 0, -9.81}), rho));
    }

    static vbe::Scene
    make_scene(const CantileverShape &shape)
    {
      const std::string k = std::to_string(shape.cells_across);
      const std::string w = std::to_string(shape.width);
      vbe::Scene         s;
      s.file                     = "deformed-cantilever";
      s.dimension                = 3;
      s.mesh.source              = "generator";
      s.mesh.generator_name      = "subdivided_hyper_rectangle";
      s.mesh.generator_arguments = std::to_string(shape.cells_along) + ", " +
                                   k + ", " + k + " : 0, 0, 0 : " +
                                   std::to_string(shape.length) + ", " + w +
                                   ", " + w + " : true";
      s.discretization.fe_degree = shape.degree;
      s.materials = {vbe::MaterialParameters{0, "neo_hookean", {}}};
      s.boundary.clamped_ids = {0};
      s.loads.gravity        = {0, 0, -9.81};
      return s;
    }

    vbe::Scene                   scene;
    vbe::Discretization<3>       disc;
    vbe::IncrementalPotential<3> potential;
    vbe::VectorType              u, direction;
  };
} // namespace vbe_test
