#include <vbe/time/integration_scheme.h>

#include <functional>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    struct Entry
    {
      std::string                                         name;
      std::string                                         description;
      std::function<std::unique_ptr<IntegrationScheme>()> make;
    };

    // The registry: a new scheme is its file and one line here.
    const std::vector<Entry> &
    registry()
    {
      static const std::vector<Entry> entries = {
        {"backward_euler",
         "first order, L-stable, dissipates (the default)",
         make_backward_euler},
        {"bdf2",
         "second order, L-stable, variable step, started with one backward "
         "Euler step",
         make_bdf2},
        {"newmark",
         "implicit Newmark beta = 1/4, gamma = 1/2: second order, conserves "
         "the energy of a linear system, not L-stable",
         make_newmark},
        {"implicit_midpoint",
         "second order, symplectic, conserves quadratic energies; "
         "minimizes over the midpoint, x_{n+1} = 2 z - x_n",
         make_implicit_midpoint}};
      return entries;
    }
  } // namespace

  std::string
  integration_scheme_names()
  {
    std::string names;
    for (const auto &entry : registry())
      names += (names.empty() ? "" : "|") + entry.name;
    return names;
  }

  std::string
  integration_scheme_descriptions()
  {
    std::string text;
    for (const auto &entry : registry())
      text += (text.empty() ? "" : "; ") + entry.name + ": " +
              entry.description;
    return text;
  }

  std::unique_ptr<IntegrationScheme>
  make_integration_scheme(const std::string &name)
  {
    for (const auto &entry : registry())
      if (entry.name == name)
        return entry.make();
    throw std::invalid_argument("unknown integrator '" + name + "'");
  }
} // namespace vbe

namespace vbe
{
  std::vector<VectorType *>
  checkpointed_vectors(const IntegrationScheme &scheme, TimeHistory &history)
  {
    std::vector<VectorType *> vectors = {&history.u, &history.v};
    if (scheme.keeps_previous_state())
      vectors.insert(vectors.end(),
                     {&history.u_previous, &history.v_previous});
    // BDF2 has its acceleration from the first step on; checkpoints come
    // after a step.
    if (scheme.needs_initial_acceleration() || scheme.keeps_previous_state())
      vectors.push_back(&history.acceleration);
    return vectors;
  }

  std::vector<const VectorType *>
  checkpointed_vectors(const IntegrationScheme &scheme,
                       const TimeHistory       &history)
  {
    TimeHistory &same = const_cast<TimeHistory &>(history); // only listed
    const auto   vectors = checkpointed_vectors(scheme, same);
    return {vectors.begin(), vectors.end()};
  }
} // namespace vbe
