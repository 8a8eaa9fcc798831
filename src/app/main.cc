// The `vbe` command line: parse the arguments, dispatch, turn every error
// into a one-line message and an exit code. No physics lives here.

#include <vbe/experiment/compare.h>
#include <vbe/experiment/run.h>
#include <vbe/experiment/sweep.h>
#include <vbe/io/output_error.h>
#include <vbe/base/input_error.h>
#include <vbe/experiment/scene.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <cstdlib>
#include <stdexcept>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

namespace
{
  const char *usage = R"(vbe: variational backward Euler for deformable bodies

usage:
  vbe run FILE.prm [--set Subsection/Entry=value ...] [--resume DIR]
                            run a scene (output: see 'Output / Directory');
                            --set replaces an entry of the file, e.g.
                            --set "Time/End time=0.5"; --resume continues
                            from the newest checkpoint of output folder DIR
                            (or from checkpoint folder DIR), see 'Output /
                            Checkpoint interval'
  vbe validate FILE.prm [--set ...]
                            parse and check a scene and its mesh; no output
  vbe compare FILE.prm [--set ...] [--variant "label: A/B=v & C/D=w" ...]
                            run the scene's Comparison variants and a
                            reference; write comparison.csv/.md/.png
  vbe sweep FILE.prm [--set ...]
                            run every combination of the scene's Sweep axes
                            and a finer reference; write sweep.csv/.md/.png
                            (work-precision, orders, error split)
  vbe parameters [--markdown]
                            every scene entry with its default and meaning
  vbe --help                this text

exit codes: 0 success, 1 the simulation failed (see its report), 2 bad
input or usage, 3 internal error. Under MPI: mpirun -np N vbe run FILE.prm
)";

  /** A mistake on the command line (not in a scene): the usage follows.
   * Its own type, so that no exception from deeper code is taken for one. */
  class UsageError : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  // Threads per rank such that ranks x threads fills, and does not
  // oversubscribe, the cores of this node.
  unsigned int
  threads_per_rank()
  {
    unsigned int local_ranks = 1;
    for (const char *name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
      if (const char *value = std::getenv(name))
        local_ranks = std::max(1, std::atoi(value));
    const unsigned int cores = std::max(1u, std::thread::hardware_concurrency());
    return std::max(1u, cores / local_ranks);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, threads_per_rank());
  dealii::deal_II_exceptions::disable_abort_on_exception();
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool     root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;

  const std::string command = argc > 1 ? argv[1] : "";
  try
    {
      if (command == "--help" || command == "-h" || command == "help")
        {
          if (root)
            std::cout << usage;
          return 0;
        }
      if (command == "parameters")
        {
          const bool markdown = argc > 2 && std::string(argv[2]) == "--markdown";
          if (argc > 3 || (argc == 3 && !markdown))
            throw UsageError("usage: vbe parameters [--markdown]");
          if (root)
            std::cout << (markdown ? vbe::parameter_reference_markdown() :
                                     vbe::parameter_reference_text());
          return 0;
        }
      if (command == "run" || command == "validate" || command == "compare" ||
          command == "sweep")
        {
          if (argc < 3)
            throw UsageError("usage: vbe " + command +
                                        " FILE.prm [--set Entry=value ...]");
          std::vector<std::string> overrides, variants;
          vbe::RunOptions          options;
          options.keep_steps = false; // a plain run's memory stays flat
          for (int i = 3; i < argc; ++i)
            {
              const std::string arg = argv[i];
              if (arg == "--set" && i + 1 < argc)
                overrides.emplace_back(argv[++i]);
              else if (arg == "--resume" && i + 1 < argc && command == "run" &&
                       options.resume_from.empty())
                options.resume_from = argv[++i];
              else if (arg == "--variant" && i + 1 < argc &&
                       command == "compare")
                variants.emplace_back(argv[++i]);
              else if (arg.rfind("--set=", 0) == 0)
                overrides.push_back(arg.substr(6));
              else
                throw UsageError("unexpected argument '" + arg +
                                            "'");
            }
          if (command == "sweep")
            {
              vbe::sweep_scene(argv[2], overrides, comm);
              return 0;
            }
          if (command == "compare")
            {
              const auto rows =
                vbe::compare_scene(argv[2], overrides, variants, comm);
              (void)rows;
              return 0;
            }
          const vbe::Scene scene = vbe::Scene::from_file(argv[2], overrides);
          if (command == "validate")
            {
              vbe::validate_scene(scene, comm);
              if (root)
                std::cout << "vbe: " << argv[2] << " is valid\n";
              return 0;
            }
          vbe::stop_on_signals();
          const vbe::RunResult result = vbe::run_scene(scene, comm, options);
          if (!result.success)
            {
              if (root)
                std::cerr << "vbe: error: " << argv[2] << ": "
                          << result.failure << '\n';
              return 1;
            }
          return 0;
        }
      throw UsageError(command.empty() ?
                                    std::string("no command given") :
                                    "unknown command '" + command + "'");
    }
  catch (const vbe::InputError &e)
    {
      if (root)
        std::cerr << "vbe: error: " << e.what() << '\n';
      return 2;
    }
  catch (const UsageError &e)
    {
      if (root)
        std::cerr << "vbe: " << e.what() << "\n\n" << usage;
      return 2;
    }
  catch (const vbe::OutputError &e)
    {
      // What was written before is whole; the run cannot go on.
      if (root)
        std::cerr << "vbe: error: " << e.what() << "; the run stopped\n";
      return 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "vbe: internal error: " << e.what() << '\n';
      return 3;
    }
}
