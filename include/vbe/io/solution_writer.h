#pragma once

#include <vbe/energy/elastic_term.h>
#include <vbe/fem/discretization.h>

#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief Writes solution-NNNNN.vtu (with a .pvtu record under MPI) and
   * keeps solution.pvd up to date, so that ParaView can open a run while
   * it is still going. Fields: displacement, velocity (nodal), J and von
   * Mises stress (cell averages over the quadrature points), material id
   * and MPI rank. Apply "Warp By Vector" on displacement to see the
   * deformed body.
   */
  template <int dim>
  class SolutionWriter
  {
  public:
    SolutionWriter(const std::string         &directory,
                   const Discretization<dim> &discretization,
                   const ElasticTerm<dim>    &elastic);

    void
    write(unsigned int step, double time, const VectorType &u,
          const VectorType &v);

    /** The series so far: (time, file name) per frame. */
    const std::vector<std::pair<double, std::string>> &
    series() const
    {
      return records;
    }

    /** Continues the series of a checkpoint and writes its solution.pvd
     * (collective; OutputError if it cannot be written). */
    void
    restore_series(std::vector<std::pair<double, std::string>> frames);

  private:
    std::string                              directory;
    const Discretization<dim>               &disc;
    const ElasticTerm<dim>                  &elastic;
    std::vector<std::pair<double, std::string>> records;
  };
} // namespace vbe
