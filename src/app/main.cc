// The `vbe` command line: parse the arguments, dispatch, turn every error
// into a one-line message and an exit code. No physics lives here.

#include <vbe/experiment/buckling.h>
#include <vbe/experiment/compare.h>
#include <vbe/experiment/run.h>
#include <vbe/experiment/sweep.h>
#include <vbe/io/output_error.h>
#include <vbe/base/input_error.h>
#include <vbe/experiment/scene.h>
#include <vbe/experiment/scene_summary.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <iomanip>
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
                            parse and check a scene and its mesh, list
                            what it models; no output files
  vbe compare FILE.prm [--set ...] [--variant "label: A/B=v & C/D=w" ...]
                            run the scene's Comparison variants (each
                            --variant adds one after them) and a
                            reference; write comparison.csv/.md/.png
  vbe sweep FILE.prm [--set ...]
                            run every combination of the scene's Sweep axes
                            and a finer reference; write sweep.csv/.md/.png
                            (work-precision, orders, error split)
  vbe buckling FILE.prm [--set ...]
                            the linear buckling load of a quasi-static
                            scene: the multiple of its loads at the end
                            time at which its stiffness at the reference
                            state first becomes singular (doc/stability.md)
  vbe parameters [--markdown]
                            every scene entry with its default and meaning
  vbe --help                this text

exit codes: 0 success, 1 the simulation failed (see its report), 2 bad
input or usage, 3 internal error. Under MPI: mpirun -np N vbe run FILE.prm
Relative paths in a scene are relative to its folder (Output, Mesh/File).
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

  /** The command line, parsed: the command and what it applies to. */
  struct CommandLine
  {
    std::string              command;
    std::string              file;      // the scene of run, validate, ...
    std::vector<std::string> overrides; // --set
    std::vector<std::string> variants;  // --variant (compare)
    vbe::RunOptions          options;   // --resume (run)
    bool                     markdown = false; // parameters --markdown
  };

  bool
  is_help(const std::string &command)
  {
    return command == "--help" || command == "-h" || command == "help";
  }

  bool
  is_scene_command(const std::string &command)
  {
    return command == "run" || command == "validate" || command == "compare" ||
           command == "sweep" || command == "buckling";
  }

  // FILE.prm and the options after it of a command that runs a scene.
  void
  parse_scene_arguments(const int argc, char **argv, CommandLine &line)
  {
    const std::string &command = line.command;
    if (argc < 3)
      throw UsageError("usage: vbe " + command +
                       " FILE.prm [--set Entry=value ...]");
    line.file               = argv[2];
    line.options.keep_steps = false; // a plain run's memory stays flat
    for (int i = 3; i < argc; ++i)
      {
        const std::string arg = argv[i];
        if (arg == "--set" && i + 1 < argc)
          line.overrides.emplace_back(argv[++i]);
        else if (arg == "--resume" && i + 1 < argc && command == "run" &&
                 line.options.resume_from.empty())
          line.options.resume_from = argv[++i];
        else if (arg == "--variant" && i + 1 < argc && command == "compare")
          line.variants.emplace_back(argv[++i]);
        else if (arg.rfind("--set=", 0) == 0)
          line.overrides.push_back(arg.substr(6));
        else
          throw UsageError("unexpected argument '" + arg + "'");
      }
  }

  // UsageError if the command line is not one that vbe knows.
  CommandLine
  parse_command_line(const int argc, char **argv)
  {
    CommandLine line;
    line.command = argc > 1 ? argv[1] : "";
    if (is_help(line.command))
      return line;
    if (line.command == "parameters")
      {
        line.markdown = argc > 2 && std::string(argv[2]) == "--markdown";
        if (argc > 3 || (argc == 3 && !line.markdown))
          throw UsageError("usage: vbe parameters [--markdown]");
        return line;
      }
    if (is_scene_command(line.command))
      {
        parse_scene_arguments(argc, argv, line);
        return line;
      }
    throw UsageError(line.command.empty() ?
                       std::string("no command given") :
                       "unknown command '" + line.command + "'");
  }

  // vbe run: 1 if the simulation failed (its reason on stderr).
  int
  run_command(const CommandLine &line, const MPI_Comm comm, const bool root)
  {
    const vbe::Scene scene = vbe::Scene::from_file(line.file, line.overrides);
    if (line.command == "validate")
      {
        const std::string mesh = vbe::validate_scene(scene, comm);
        if (root)
          {
            std::cout << "vbe: " << line.file << " is valid; " << mesh
                      << "; it models\n";
            for (const std::string &term : vbe::energy_term_lines(scene))
              std::cout << "       " << term << '\n';
          }
        return 0;
      }
    vbe::stop_on_signals();
    const vbe::RunResult result = vbe::run_scene(scene, comm, line.options);
    if (!result.success)
      {
        if (root)
          std::cerr << "vbe: error: " << line.file << ": " << result.failure
                    << '\n';
        return 1;
      }
    return 0;
  }

  // The exit code of the command (errors are thrown).
  int
  dispatch(const CommandLine &line, const MPI_Comm comm, const bool root)
  {
    if (is_help(line.command))
      {
        if (root)
          std::cout << usage;
        return 0;
      }
    if (line.command == "parameters")
      {
        if (root)
          std::cout << (line.markdown ? vbe::parameter_reference_markdown() :
                                        vbe::parameter_reference_text());
        return 0;
      }
    if (line.command == "sweep")
      {
        vbe::sweep_scene(line.file, line.overrides, comm);
        return 0;
      }
    if (line.command == "buckling")
      {
        const vbe::BucklingLoad b = vbe::linear_buckling_load(
          vbe::Scene::from_file(line.file, line.overrides), comm);
        if (root)
          {
            std::cout << std::setprecision(10);
            if (std::isinf(b.load_factor))
              std::cout << "vbe: linear buckling: none below 1e6 times the "
                           "loads at t = "
                        << b.end_time << '\n';
            else
              std::cout << "vbe: linear buckling: load factor "
                        << b.load_factor << " of the loads at t = "
                        << b.end_time << " (multiplicity " << b.multiplicity
                        << ", " << b.factorizations << " factorizations)\n";
          }
        return 0;
      }
    if (line.command == "compare")
      {
        const auto rows =
          vbe::compare_scene(line.file, line.overrides, line.variants, comm);
        (void)rows;
        return 0;
      }
    return run_command(line, comm, root); // run or validate
  }

  // Every error becomes a one-line message and the exit code of its kind:
  // 2 bad input or usage, 1 an output that cannot be written, 3 internal.
  int
  exit_code_of(const std::exception_ptr &error, const bool root)
  {
    try
      {
        std::rethrow_exception(error);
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
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, threads_per_rank());
  dealii::deal_II_exceptions::disable_abort_on_exception();
  const MPI_Comm comm = MPI_COMM_WORLD;
  const bool     root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
  try
    {
      return dispatch(parse_command_line(argc, argv), comm, root);
    }
  catch (const std::exception &)
    {
      return exit_code_of(std::current_exception(), root);
    }
}
