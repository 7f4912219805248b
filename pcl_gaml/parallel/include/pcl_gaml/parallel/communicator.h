#pragma once
/// \file communicator.h
/// The processes of one job. Started by `mpirun -np N`, a program that holds a Session is N
/// processes (ranks) of MPI_COMM_WORLD; started on its own it is one process, and every call
/// below is then a copy or a no-op. MPI stays inside the library (no header here includes
/// mpi.h); a build without MPI has the same API and always one process.
///
/// Usage:
///
///   int main(int argc, char** argv) {
///     pcl_gaml::parallel::Session session(argc, argv);  // MPI_Init under mpirun only
///     const auto& world = pcl_gaml::parallel::Communicator::world();
///     std::string mine = doMyShare(world.rank(), world.size());
///     std::vector<std::string> all = world.gather(mine);  // rank 0: every rank's, in order
///     if (world.root()) writeResults(all);
///   }
#include <string>
#include <vector>

namespace pcl_gaml::parallel {

/// True when an MPI launcher started this process (OpenMPI's mpirun, MPICH/Hydra, PMIx,
/// Slurm's srun): the environment names the job's size.
bool launchedByMpi();
/// The job's processes on this machine as the launcher tells them (1 when not launched by
/// MPI); e.g. to divide the cores among them.
int localProcesses();
/// True when this build can run as several processes (it was built with MPI).
bool mpiAvailable();

/// Initialises MPI for the process's lifetime when launchedByMpi(), else does nothing.
/// Throws std::runtime_error when launched by mpirun with more than one process but built
/// without MPI: every process would do the whole job and write the same files.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
};

class Communicator {
 public:
  /// The job: MPI_COMM_WORLD inside a Session under mpirun, else a single process.
  static const Communicator& world();
  /// This process alone (rank 0 of 1), e.g. for work that only rank 0 does.
  static const Communicator& self();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool root() const { return rank_ == 0; }
  /// More than one process: the work is split.
  bool distributed() const { return size_ > 1; }

  void barrier() const;
  /// Every rank's bytes, in rank order, on rank 0; an empty vector on the others.
  std::vector<std::string> gather(const std::string& mine) const;
  /// Rank 0's bytes on every rank.
  std::string broadcast(const std::string& bytes) const;
  /// Element-wise sums over the ranks, in place. Reduced on rank 0 and broadcast from it, so
  /// every rank holds the same bits (data-parallel training keeps identical weights so).
  void sum(std::vector<float>& values) const;
  void sum(std::vector<double>& values) const;
  /// Ends the whole job (every rank) with this exit code. Alone: std::exit.
  [[noreturn]] void abort(int exit_code) const;

  /// Small one-way messages to rank 0 (job progress), apart from the collectives above.
  void post(int tag, long value) const;
  /// Rank 0: a posted message if one is waiting (from_rank, tag, value); false otherwise.
  bool poll(int& from_rank, int& tag, long& value) const;
  /// Rank 0: waits for the next posted message.
  void receive(int& from_rank, int& tag, long& value) const;

 private:
  Communicator() = default;
  static Communicator& instance();
  friend class Session;
  int rank_ = 0, size_ = 1;
};

}  // namespace pcl_gaml::parallel
