#include <vbe/io/checkpoint.h>
#include <vbe/io/output_error.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>

namespace vbe
{
  namespace
  {
    namespace fs = std::filesystem;

    const std::string state_file   = "state.txt";
    const std::string state_header = "vbe checkpoint 1";
    const std::string rank_header  = "vbe checkpoint rank 1\n";

    std::string
    rank_file(const unsigned int rank)
    {
      return "rank-" + dealii::Utilities::int_to_string(rank, 4) + ".bin";
    }

    // Doubles as C99 hex floats: every bit survives the text file.
    std::string
    exact(const double value)
    {
      std::ostringstream out;
      out << std::hexfloat << value;
      return out.str();
    }

    /** The message of the lowest rank that failed, on every rank ("" if
     * none did): the error a user reads names the real cause. */
    std::string
    first_failure(const std::string &failure, MPI_Comm comm)
    {
      if (dealii::Utilities::MPI::max(failure.empty() ? 0 : 1, comm) == 0)
        return "";
      for (const auto &f : dealii::Utilities::MPI::all_gather(comm, failure))
        if (!f.empty())
          return f;
      return "";
    }

    template <typename T>
    void
    put(std::string &bytes, const T &value)
    {
      bytes.append(reinterpret_cast<const char *>(&value), sizeof(T));
    }

    template <typename T>
    bool
    take(const std::string &bytes, std::size_t &at, T &value)
    {
      if (bytes.size() < at + sizeof(T))
        return false;
      std::memcpy(&value, bytes.data() + at, sizeof(T));
      at += sizeof(T);
      return true;
    }

    // Per rank: owned indices, the vectors (x_n, v_n and the
    // integrator's history), then the fingerprint of all of it.
    std::string
    rank_bytes(const dealii::IndexSet                &owned,
               const std::vector<const VectorType *> &vectors)
    {
      std::string bytes = rank_header;
      put(bytes, static_cast<std::uint64_t>(owned.n_elements()));
      for (const auto i : owned)
        put(bytes, static_cast<std::uint64_t>(i));
      for (const VectorType *vector : vectors)
        for (const auto i : owned)
          put(bytes, static_cast<double>((*vector)[i]));
      put(bytes, fingerprint(bytes));
      return bytes;
    }

    // The reason the rank file does not fit, or "" after reading its
    // vectors (the owned entries, in the order of the index set).
    std::string
    read_rank_bytes(const std::string                 &path,
                    const dealii::IndexSet            &owned,
                    std::vector<std::vector<double>>  &vectors)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in)
        return path + ": cannot be read";
      const std::string bytes((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
      std::uint64_t stored = 0;
      if (bytes.size() < rank_header.size() + 2 * sizeof(std::uint64_t) ||
          bytes.compare(0, rank_header.size(), rank_header) != 0)
        return path + ": not a vbe checkpoint file";
      std::size_t end = bytes.size() - sizeof(std::uint64_t);
      std::memcpy(&stored, bytes.data() + end, sizeof(stored));
      if (stored != fingerprint(bytes.substr(0, end)))
        return path + ": damaged (its checksum does not match)";
      std::size_t   at = rank_header.size();
      std::uint64_t n  = 0;
      take(bytes, at, n);
      const std::size_t rest = end - at; // indices, then the vectors
      if (n != owned.n_elements() ||
          (n == 0 ? rest != 0 : rest % (n * sizeof(double)) != 0))
        return path + ": written for another partition of the mesh (" +
               std::to_string(n) + " owned dofs here " +
               std::to_string(owned.n_elements()) + ")";
      const std::size_t stored_vectors =
        n == 0 ? vectors.size() : rest / (n * sizeof(double)) - 1;
      if (n > 0 && stored_vectors != vectors.size())
        return path + ": holds " + std::to_string(stored_vectors) +
               " vectors per dof, this run's integrator keeps " +
               std::to_string(vectors.size());
      for (const auto i : owned)
        {
          std::uint64_t index = 0;
          take(bytes, at, index);
          if (index != i)
            return path +
                   ": written for another partition of the mesh (owned dofs "
                   "differ)";
        }
      for (std::vector<double> &values : vectors)
        {
          values.resize(n);
          for (double &x : values)
            take(bytes, at, x);
        }
      return "";
    }

    void
    write_state(std::ostream &out, const CheckpointState &state,
                const CheckpointIdentity &identity)
    {
      out << state_header << '\n'
          << "step " << state.step << '\n'
          << "last_written " << state.last_written << '\n'
          << "time " << exact(state.time) << '\n'
          << "time_step " << exact(state.time_step) << '\n'
          << "wall_seconds " << exact(state.wall_seconds) << '\n'
          << "ranks " << identity.n_ranks << '\n'
          << "dofs " << identity.n_dofs << '\n'
          << "cells " << identity.n_cells << '\n'
          << "scene " << identity.scene_hash << '\n'
          << "mesh " << identity.mesh_hash << '\n';
      for (const auto &[name, bytes] : state.csv_bytes)
        out << "csv " << bytes << ' ' << name << '\n';
      for (const auto &[time, name] : state.frames)
        out << "frame " << exact(time) << ' ' << name << '\n';
      for (const auto &[name, value] : state.term_state)
        out << "term " << exact(value) << ' ' << name << '\n';
      out << "end\n";
    }

    // Parses state.txt; the reason it is not one, or "".
    std::string
    parse_state(const std::string &path, CheckpointState &state,
                CheckpointIdentity &identity)
    {
      std::ifstream in(path);
      std::string   line;
      if (!in || !std::getline(in, line) || line != state_header)
        return path + ": not a vbe checkpoint";
      bool ended = false;
      while (std::getline(in, line))
        {
          if (line == "end")
            {
              ended = true;
              break;
            }
          std::istringstream words(line);
          std::string        key, value;
          words >> key >> value;
          std::string rest;
          std::getline(words >> std::ws, rest);
          char *stop = nullptr;
          if (key == "time" || key == "time_step" || key == "wall_seconds")
            {
              const double x = std::strtod(value.c_str(), &stop);
              (key == "time" ? state.time :
               key == "time_step" ? state.time_step : state.wall_seconds) = x;
            }
          else if (key == "frame")
            state.frames.emplace_back(std::strtod(value.c_str(), &stop), rest);
          else if (key == "term")
            state.term_state.emplace_back(rest, std::strtod(value.c_str(), &stop));
          else
            {
              const unsigned long long n = std::strtoull(value.c_str(), &stop, 10);
              if (key == "step")
                state.step = n;
              else if (key == "last_written")
                state.last_written = n;
              else if (key == "ranks")
                identity.n_ranks = n;
              else if (key == "dofs")
                identity.n_dofs = n;
              else if (key == "cells")
                identity.n_cells = n;
              else if (key == "scene")
                identity.scene_hash = n;
              else if (key == "mesh")
                identity.mesh_hash = n;
              else if (key == "csv")
                state.csv_bytes.emplace_back(rest, n);
              else
                return path + ": unknown line '" + line + "'";
            }
          if (value.empty() || stop == value.c_str() || *stop != '\0' ||
              ((key == "csv" || key == "frame" || key == "term") &&
               rest.empty()))
            return path + ": malformed line '" + line + "'";
        }
      return ended ? "" : path + ": incomplete (no 'end' line)";
    }

    // Why the checkpoint does not belong to this run, or "".
    std::string
    identity_mismatch(const CheckpointIdentity &saved,
                      const CheckpointIdentity &now)
    {
      if (saved.scene_hash != now.scene_hash)
        return "the scene differs from the one the checkpoint was written "
               "with (its copy is parameters.prm of the output folder; only "
               "Output/Directory, Quiet, Checkpoint [wall] interval and "
               "Time/End time may change)";
      if (saved.mesh_hash != now.mesh_hash)
        return "the mesh file changed since the checkpoint was written";
      if (saved.n_ranks != now.n_ranks)
        return "written by " + std::to_string(saved.n_ranks) +
               " rank(s); resume with mpirun -np " +
               std::to_string(saved.n_ranks) + " (this run has " +
               std::to_string(now.n_ranks) + ")";
      if (saved.n_dofs != now.n_dofs || saved.n_cells != now.n_cells)
        return "written for a mesh of " + std::to_string(saved.n_cells) +
               " cells and " + std::to_string(saved.n_dofs) +
               " dofs; this scene has " + std::to_string(now.n_cells) +
               " and " + std::to_string(now.n_dofs);
      return "";
    }

    std::vector<fs::path>
    whole_checkpoints(const fs::path &folder)
    {
      std::vector<fs::path> found;
      std::error_code       ignored;
      if (!fs::is_directory(folder, ignored))
        return found;
      for (const auto &entry : fs::directory_iterator(folder, ignored))
        {
          const std::string name = entry.path().filename().string();
          if (name.rfind("checkpoint-", 0) == 0 &&
              name.find('.') == std::string::npos &&
              fs::is_regular_file(entry.path() / state_file, ignored))
            found.push_back(entry.path());
        }
      std::sort(found.begin(), found.end()); // zero-padded step numbers
      return found;
    }
  } // namespace

  std::uint64_t
  fingerprint(const std::string &bytes)
  {
    std::uint64_t hash = 14695981039346656037ull;
    for (const char c : bytes)
      {
        hash ^= static_cast<unsigned char>(c);
        hash *= 1099511628211ull;
      }
    return hash;
  }

  std::uint64_t
  settings_fingerprint(const std::string &settings)
  {
    static const std::vector<std::string> may_change = {
      "Output/Directory", "Output/Quiet", "Output/Checkpoint interval",
      "Output/Checkpoint wall interval", "Time/End time"};
    std::vector<std::string> sections;
    std::string              kept, line;
    std::istringstream       in(settings);
    while (std::getline(in, line))
      {
        std::istringstream words(line);
        std::string        word;
        words >> word;
        if (word == "subsection")
          {
            std::string name;
            std::getline(words >> std::ws, name);
            sections.push_back(name);
          }
        else if (word == "end" && !sections.empty())
          sections.pop_back();
        else if (word == "set")
          {
            std::string entry;
            std::getline(words >> std::ws, entry, '=');
            while (!entry.empty() && entry.back() == ' ')
              entry.pop_back();
            std::string path;
            for (const auto &s : sections)
              path += s + "/";
            if (std::find(may_change.begin(), may_change.end(), path + entry) !=
                may_change.end())
              continue;
          }
        kept += line + '\n';
      }
    return fingerprint(kept);
  }

  std::uint64_t
  file_fingerprint(const std::string &path)
  {
    std::ifstream in(path, std::ios::binary);
    if (!in)
      return 0;
    return fingerprint(std::string((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>()));
  }

  std::string
  checkpoint_folder(const std::string &output_directory)
  {
    return output_directory + "/checkpoints";
  }

  void
  write_checkpoint(const std::string        &output_directory,
                   const CheckpointState    &state,
                   const CheckpointIdentity &identity,
                   const dealii::IndexSet   &owned_dofs,
                   const std::vector<const VectorType *> &vectors,
                   MPI_Comm                  comm,
                   const unsigned int        keep)
  {
    const bool     root  = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const fs::path base  = checkpoint_folder(output_directory);
    const fs::path final = base / ("checkpoint-" +
                                   dealii::Utilities::int_to_string(state.step, 6));
    const fs::path partial = final.string() + ".partial";
    std::string    failure;
    try
      {
        if (root)
          {
            fs::remove_all(partial);
            fs::create_directories(partial);
          }
      }
    catch (const std::exception &e)
      {
        failure = "cannot create " + partial.string() + ": " + e.what();
      }
    if (!(failure = first_failure(failure, comm)).empty())
      throw OutputError(failure);

    const std::string bytes = rank_bytes(owned_dofs, vectors);
    try
      {
        write_whole_file(
          (partial / rank_file(dealii::Utilities::MPI::this_mpi_process(comm)))
            .string(),
          [&](std::ostream &out) { out.write(bytes.data(), bytes.size()); });
      }
    catch (const OutputError &e)
      {
        failure = e.what();
      }
    if (!(failure = first_failure(failure, comm)).empty())
      throw OutputError(failure);

    // The state is written last: a folder without it is not a checkpoint.
    if (root)
      try
        {
          write_whole_file((partial / state_file).string(),
                           [&](std::ostream &out) {
                             write_state(out, state, identity);
                           });
          fs::remove_all(final);
          fs::rename(partial, final);
          const auto all = whole_checkpoints(base);
          for (std::size_t i = 0; i + keep < all.size(); ++i)
            fs::remove_all(all[i]);
        }
      catch (const std::exception &e)
        {
          failure = "cannot complete " + final.string() + ": " + e.what();
        }
    if (!(failure = first_failure(failure, comm)).empty())
      throw OutputError(failure);
  }

  std::string
  find_checkpoint(const std::string &path)
  {
    std::error_code ignored;
    if (fs::is_regular_file(fs::path(path) / state_file, ignored))
      return path;
    if (!fs::is_directory(path, ignored))
      throw InputError(path, "--resume", "no such folder");
    const auto all = whole_checkpoints(checkpoint_folder(path));
    if (all.empty())
      throw InputError(path, "--resume",
                       "holds no checkpoint (neither a state.txt nor a "
                       "checkpoints/checkpoint-* folder with one)");
    return all.back().string();
  }

  CheckpointState
  read_checkpoint(const std::string        &folder,
                  const std::string        &output_directory,
                  const CheckpointIdentity &identity,
                  const dealii::IndexSet   &owned_dofs,
                  const std::vector<VectorType *> &vectors,
                  MPI_Comm                  comm)
  {
    const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
    CheckpointState    state;
    CheckpointIdentity saved;
    std::string        failure =
      parse_state(folder + "/" + state_file, state, saved);
    if (failure.empty())
      failure = identity_mismatch(saved, identity);
    std::vector<std::vector<double>> values(vectors.size());
    if (failure.empty())
      failure = read_rank_bytes(folder + "/" + rank_file(rank), owned_dofs,
                                values);
    if (failure.empty() && rank == 0)
      for (const auto &[name, bytes] : state.csv_bytes)
        {
          std::error_code    error;
          const std::string  csv  = output_directory + "/" + name;
          const std::uintmax_t size = fs::file_size(csv, error);
          if (error || size < bytes)
            failure = csv + ": " +
                      (error ? std::string("missing") :
                               "shorter than at the checkpoint (" +
                                 std::to_string(size) + " < " +
                                 std::to_string(bytes) + " bytes)") +
                      "; cannot continue its rows";
        }
    if (!(failure = first_failure(failure, comm)).empty())
      throw InputError(folder, "--resume", failure);
    std::vector<dealii::types::global_dof_index> indices;
    for (const auto i : owned_dofs)
      indices.push_back(i);
    for (std::size_t k = 0; k < vectors.size(); ++k)
      {
        vectors[k]->set(indices, values[k]);
        vectors[k]->compress(dealii::VectorOperation::insert);
      }
    return state;
  }
} // namespace vbe
