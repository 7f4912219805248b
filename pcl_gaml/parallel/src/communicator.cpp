#include "pcl_gaml/parallel/communicator.h"

#include <climits>
#include <cstdlib>
#include <stdexcept>

#ifdef GAML_WITH_MPI
// The C API only: OpenMPI's (deprecated) C++ bindings would need libmpi_cxx.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace pcl_gaml::parallel {

namespace {
int envInt(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return -1;
  char* end = nullptr;
  const long x = std::strtol(v, &end, 10);
  return *end == '\0' && x > 0 && x < INT_MAX ? static_cast<int>(x) : -1;
}
// The job size an MPI launcher put in the environment (-1: none).
int launcherSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const int n = envInt(name);
    if (n > 0) return n;
  }
  return std::getenv("PMIX_RANK") || std::getenv("PMI_RANK") ? 1 : -1;
}

#ifdef GAML_WITH_MPI
bool g_initialised = false;
MPI_Comm g_posts = MPI_COMM_NULL;  // a duplicate of the world for post/poll: apart from collectives
constexpr int kPostTagBase = 100;

void check(int code, const char* what) {
  if (code != MPI_SUCCESS)
    throw std::runtime_error(std::string("MPI: ") + what + " failed (code " + std::to_string(code) + ")");
}
int count(size_t n) {
  if (n > static_cast<size_t>(INT_MAX)) throw std::runtime_error("MPI: a message of more than 2^31 elements");
  return static_cast<int>(n);
}
template <class T>
void reduceThenBroadcast(std::vector<T>& v, MPI_Datatype type) {
  std::vector<T> out(v.size());
  check(MPI_Reduce(v.data(), out.data(), count(v.size()), type, MPI_SUM, 0, MPI_COMM_WORLD), "MPI_Reduce");
  if (Communicator::world().root()) v.swap(out);
  check(MPI_Bcast(v.data(), count(v.size()), type, 0, MPI_COMM_WORLD), "MPI_Bcast");
}
#endif
}  // namespace

bool launchedByMpi() { return launcherSize() > 0; }

int localProcesses() {
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", "PMIX_LOCAL_SIZE"}) {
    const int n = envInt(name);
    if (n > 0) return n;
  }
  return 1;
}

bool mpiAvailable() {
#ifdef GAML_WITH_MPI
  return true;
#else
  return false;
#endif
}

Session::Session(int& argc, char**& argv) {
  const int n = launcherSize();
  if (n <= 0) return;
#ifdef GAML_WITH_MPI
  int provided = 0;
  // Worker threads report progress (JobProgress serialises its calls): SERIALIZED suffices.
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  g_initialised = true;
  // Errors end the job with a message rather than leaving the other ranks waiting.
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_ARE_FATAL);
  check(MPI_Comm_dup(MPI_COMM_WORLD, &g_posts), "MPI_Comm_dup");
  Communicator& w = Communicator::instance();
  check(MPI_Comm_rank(MPI_COMM_WORLD, &w.rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(MPI_COMM_WORLD, &w.size_), "MPI_Comm_size");
#else
  (void)argc;
  (void)argv;
  if (n > 1)
    throw std::runtime_error("started by mpirun as one of " + std::to_string(n) +
                             " processes, but this build has no MPI: each would do the whole job and write the same "
                             "files. Rebuild with MPI (Debian: libopenmpi-dev openmpi-bin), or run one process");
#endif
}

Session::~Session() {
#ifdef GAML_WITH_MPI
  if (g_initialised) {
    MPI_Comm_free(&g_posts);
    MPI_Finalize();
    g_initialised = false;
  }
#endif
}

Communicator& Communicator::instance() {
  static Communicator world;
  return world;
}
const Communicator& Communicator::world() { return instance(); }
const Communicator& Communicator::self() {
  static const Communicator alone;
  return alone;
}

void Communicator::barrier() const {
#ifdef GAML_WITH_MPI
  if (distributed()) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
#endif
}

std::vector<std::string> Communicator::gather(const std::string& mine) const {
  if (!distributed()) return {mine};
#ifdef GAML_WITH_MPI
  const int n = count(mine.size());
  std::vector<int> sizes(root() ? size_ : 0), offsets(root() ? size_ : 0);
  check(MPI_Gather(&n, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::string all;
  if (root()) {
    size_t total = 0;
    for (int r = 0; r < size_; ++r) offsets[r] = count(total), total += static_cast<size_t>(sizes[r]);
    all.resize(total);
  }
  check(MPI_Gatherv(mine.data(), n, MPI_CHAR, root() ? &all[0] : nullptr, sizes.data(), offsets.data(), MPI_CHAR, 0,
                    MPI_COMM_WORLD),
        "MPI_Gatherv");
  std::vector<std::string> out;
  for (int r = 0; root() && r < size_; ++r) out.push_back(all.substr(offsets[r], sizes[r]));
  return out;
#else
  return {mine};
#endif
}

std::string Communicator::broadcast(const std::string& bytes) const {
  if (!distributed()) return bytes;
#ifdef GAML_WITH_MPI
  long n = static_cast<long>(bytes.size());
  check(MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string out = root() ? bytes : std::string(static_cast<size_t>(n), '\0');
  check(MPI_Bcast(&out[0], count(out.size()), MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return out;
#else
  return bytes;
#endif
}

void Communicator::sum(std::vector<float>& values) const {
#ifdef GAML_WITH_MPI
  if (distributed()) reduceThenBroadcast(values, MPI_FLOAT);
#else
  (void)values;
#endif
}

void Communicator::sum(std::vector<double>& values) const {
#ifdef GAML_WITH_MPI
  if (distributed()) reduceThenBroadcast(values, MPI_DOUBLE);
#else
  (void)values;
#endif
}

void Communicator::abort(int exit_code) const {
#ifdef GAML_WITH_MPI
  if (g_initialised) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

void Communicator::post(int tag, long value) const {
#ifdef GAML_WITH_MPI
  if (distributed()) check(MPI_Send(&value, 1, MPI_LONG, 0, kPostTagBase + tag, g_posts), "MPI_Send");
#else
  (void)tag;
  (void)value;
#endif
}

bool Communicator::poll(int& from_rank, int& tag, long& value) const {
#ifdef GAML_WITH_MPI
  if (!distributed()) return false;
  int flag = 0;
  MPI_Status status;
  check(MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, g_posts, &flag, &status), "MPI_Iprobe");
  if (!flag) return false;
  check(MPI_Recv(&value, 1, MPI_LONG, status.MPI_SOURCE, status.MPI_TAG, g_posts, MPI_STATUS_IGNORE), "MPI_Recv");
  from_rank = status.MPI_SOURCE;
  tag = status.MPI_TAG - kPostTagBase;
  return true;
#else
  (void)from_rank;
  (void)tag;
  (void)value;
  return false;
#endif
}

void Communicator::receive(int& from_rank, int& tag, long& value) const {
#ifdef GAML_WITH_MPI
  if (!distributed()) throw std::logic_error("Communicator::receive: one process has no one to hear from");
  MPI_Status status;
  check(MPI_Recv(&value, 1, MPI_LONG, MPI_ANY_SOURCE, MPI_ANY_TAG, g_posts, &status), "MPI_Recv");
  from_rank = status.MPI_SOURCE;
  tag = status.MPI_TAG - kPostTagBase;
#else
  (void)from_rank;
  (void)tag;
  (void)value;
  throw std::logic_error("Communicator::receive: one process has no one to hear from");
#endif
}

}  // namespace pcl_gaml::parallel
