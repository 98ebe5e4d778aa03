#pragma once
// A parallel loop over [0, n) in contiguous chunks, one per thread, joined before it returns.
// Threads are started per call (tens of microseconds, against the milliseconds of the loops
// that use it) and wait by joining, never by spinning: OpenMP's spinning barriers made a beat
// ten times slower when other jobs shared the cores (make -j, ctest -j).
// The thread count is HEART_THREADS, else OMP_NUM_THREADS, else the hardware's.
// body(begin, end) must only write to what its range owns; the first exception is rethrown.
// A thread gets at least `grain` items (fewer threads run if n is small).
#include <cstddef>
#include <functional>

namespace heart {

int thread_count();
void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body,
                  std::size_t grain = 256);

}  // namespace heart
