#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

// Unit tests run on one rank with one thread: they check mathematics, not speed.
int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
