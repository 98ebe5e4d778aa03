#include "heart/linalg/blas.h"

#include <dlfcn.h>

#include <climits>
#include <cstdlib>

#include "heart/core/parallel.h"

namespace heart {

void set_blas_threads(int n) {
  using SetThreads = void (*)(int);
  static const auto set =
      reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (set) set(n);
}

ParallelBlas::ParallelBlas() {
  set_blas_threads(thread_count());
}
ParallelBlas::~ParallelBlas() {
  set_blas_threads(1);
}

std::string blas_kernels() {
  using CoreName = char* (*)();
  const auto name = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  const char* core = name ? name() : nullptr;
  return core ? core : "";
}

std::string blas_library() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dgemm_), &info) && info.dli_fname) {
    char resolved[PATH_MAX];
    if (realpath(info.dli_fname, resolved)) return resolved;
    return info.dli_fname;
  }
  return "unknown";
}

}  // namespace heart
