// Compiled into each executable that runs LibTorch (gaml, the examples, the test binaries and
// benchmarks) through the CMake target gaml_passive_openmp; it cannot live in a shared library.
//
// LibTorch's OpenMP team (libgomp) spins at every barrier before it sleeps (GOMP_SPINCOUNT
// 300000 when OMP_WAIT_POLICY is unset). On a machine where another process holds a core, the
// spinning thread keeps the core its descheduled partner needs: scripts/thread_policy measured
// the network at 31 ms idle and 501 ms beside one busy process per core, end to end 5.35x its
// idle time; with OMP_WAIT_POLICY=PASSIVE 32 ms idle and 106 ms loaded (2.00x), the idle time
// unchanged. So PASSIVE is the default here, unless the environment sets a policy.
//
// libgomp reads the variable once, in its own initialiser, before main. Setting it from this
// program is too late, and even from the executable's .preinit_array (which runs before every
// shared library's initialiser) setenv() does not hold: libc's own initialiser, after it, resets
// the environment to the one the process started with. So the process starts itself again,
// from .preinit_array, with the variables added: before any library's initialiser has run
// (LibTorch's are most of the start-up time), so the cost is one more load of the libraries
// (0.33 s: `gaml version` took 1.05 s against 0.72 s with the variable set). If the exec fails,
// the program goes on with libgomp's default. Setting OMP_WAIT_POLICY or GOMP_SPINCOUNT (to
// anything) skips it; ctest sets OMP_WAIT_POLICY for the test binaries.
//
// Session 34: with PASSIVE, libgomp sleeps at once at every barrier (GOMP_SPINCOUNT 0), and
// waking the partner thread costs 30-40 us on this VM per parallel region: a 9-row 128 x 128
// product took 42 us, the 64 KB reorder of its weights 34 us, and a frame's network runs
// hundreds of regions. A short spin first (GOMP_SPINCOUNT=10000, with PASSIVE after it) keeps
// the partner awake between back-to-back regions: gaml bench, three idle pairs, the crop's
// network 10.6-11.1 -> 9.2-9.9 ms and a VGA frame's 50.6-51.8 -> 44.7-45.8; beside a busy
// process per core, four pairs, the loaded frame 88.7-101.4 -> 80.1-100.6 ms (the network
// runs one thread there anyway). 100000 spins gained as much idle and nothing loaded (two pairs).
#include <unistd.h>

#include <cstring>

namespace {

constexpr char kPassive[] = "OMP_WAIT_POLICY=PASSIVE";
constexpr char kShortSpin[] = "GOMP_SPINCOUNT=10000";

void passiveOpenMpWait(int /*argc*/, char** argv, char** envp) {
  // Only async-signal-safe work here: libc is not initialised yet (no getenv, no malloc).
  static char* env[8192];  // static storage: nothing is allocated before libc is up
  size_t n = 0;
  for (; envp != nullptr && envp[n] != nullptr; ++n)
    if (std::strncmp(envp[n], "OMP_WAIT_POLICY=", 16) == 0 || std::strncmp(envp[n], "GOMP_SPINCOUNT=", 15) == 0)
      return;  // the user's choice
  if (argv == nullptr || argv[0] == nullptr || n + 3 > sizeof(env) / sizeof(env[0])) return;
  for (size_t i = 0; i < n; ++i) env[i] = envp[i];
  env[n] = const_cast<char*>(kPassive);
  env[n + 1] = const_cast<char*>(kShortSpin);
  env[n + 2] = nullptr;
  execve("/proc/self/exe", argv, env);
}

__attribute__((section(".preinit_array"), used)) void (*const kPassiveOpenMpWait)(int, char**, char**) =
    &passiveOpenMpWait;

}  // namespace
