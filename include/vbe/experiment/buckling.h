#pragma once

#include <vbe/experiment/scene.h>

#include <mpi.h>

namespace vbe
{
  /** The linear buckling load of a scene (`vbe buckling`). */
  struct BucklingLoad
  {
    /** lambda_cr: K_0 + lambda K_1 is singular first at this multiple of
     * the scene's loads at the end time (infinity: none up to 1e6). */
    double       load_factor = 0.0;
    /** Eigenvalues of the pencil crossing zero together at lambda_cr. */
    unsigned int multiplicity = 0;
    /** Factorizations the bisection took. */
    unsigned int factorizations = 0;
    double       end_time = 0.0;
  };

  /**
   * The finite-element linear buckling load of a quasi-static scene: the
   * smallest lambda > 0 at which K_0 + lambda K_1 is singular, K_0 the
   * Hessian of E at the reference state and K_1 its derivative along the
   * linear response u_1 = K_0^{-1} f to the loads f at the end time (the
   * initial-stress matrix of the linear stress, with the first-order
   * initial-displacement terms), by a central difference of Hessians at
   * +-eps u_1. lambda is found by bisection on Sylvester's count: MUMPS'
   * negative pivots of K_0 + lambda K_1 are the pencil's eigenvalues
   * below lambda (a Sturm-sequence check, exact at every lambda), to a
   * relative 1e-8. Throws InputError for a dynamic scene or one with
   * prescribed motion (its reference state and loads are not those of a
   * dead-load problem). Collective.
   */
  BucklingLoad
  linear_buckling_load(const Scene &scene, MPI_Comm communicator);
} // namespace vbe
