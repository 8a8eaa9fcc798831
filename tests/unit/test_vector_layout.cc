// The vectors of a Discretization share their Epetra maps.
//
// A ghosted map holds the index list, a hash table and a directory, about
// three times the vector's values (42 MB of directories per rank at 526k
// Q2 dofs when every vector made its own), so reinit_vector and
// reinit_ghosted_vector hand out one map each. Shared is checked by the
// map's data pointer (Epetra maps are reference counted); and a shared
// ghosted vector must still be a ghosted vector: owned + relevant entries,
// filled from an owned vector by assignment.

#include <vbe/fem/discretization.h>

#include "box_scene.h"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

TEST(Discretization, VectorsShareOneMapEach)
{
  using namespace vbe;
  const Scene scene =
    vbe_test::neo_hookean_box(3, 2, "4, 2, 2 : 0, 0, 0 : 1, 0.5, 0.5 : true");
  const Discretization<3> disc(discretization_settings(scene), MPI_COMM_WORLD);

  VectorType owned_a, owned_b, ghosted_a, ghosted_b;
  disc.reinit_vector(owned_a);
  disc.reinit_vector(owned_b);
  disc.reinit_ghosted_vector(ghosted_a);
  disc.reinit_ghosted_vector(ghosted_b);
  EXPECT_EQ(owned_a.trilinos_vector().Map().DataPtr(),
            owned_b.trilinos_vector().Map().DataPtr());
  EXPECT_EQ(ghosted_a.trilinos_vector().Map().DataPtr(),
            ghosted_b.trilinos_vector().Map().DataPtr());

  EXPECT_FALSE(owned_a.has_ghost_elements());
  // Ghosts where there are: none on one rank.
  EXPECT_EQ(ghosted_a.has_ghost_elements(),
            disc.relevant_dofs.n_elements() > disc.owned_dofs.n_elements());
  EXPECT_EQ(dealii::Utilities::MPI::max(ghosted_a.has_ghost_elements() ? 1 : 0,
                                        MPI_COMM_WORLD),
            dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1 ? 1 : 0);
  EXPECT_EQ(owned_a.locally_owned_elements(), disc.owned_dofs);
  EXPECT_EQ(ghosted_a.locally_owned_elements(), disc.owned_dofs);
  EXPECT_EQ(static_cast<unsigned int>(ghosted_a.trilinos_vector().MyLength()),
            disc.relevant_dofs.n_elements());

  // Values from the owner, on every relevant entry (ghosts included).
  for (const auto i : disc.owned_dofs)
    owned_a[i] = std::sin(1.0 + i);
  owned_a.compress(dealii::VectorOperation::insert);
  ghosted_a = owned_a;
  for (const auto i : disc.relevant_dofs)
    EXPECT_EQ(ghosted_a[i], std::sin(1.0 + i)) << i;
  // A second reinit zeroes and keeps the map.
  disc.reinit_ghosted_vector(ghosted_a);
  EXPECT_EQ(ghosted_a.trilinos_vector().Map().DataPtr(),
            ghosted_b.trilinos_vector().Map().DataPtr());
  EXPECT_EQ(ghosted_a.linfty_norm(), 0.0);
}
