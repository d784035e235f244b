#pragma once
/// @file
/// ParallelFor: the one parallel loop of the analysis tools (return-map Jacobians, sweeps,
/// basins), with one thread budget for the whole process.
///
/// Budget. The outermost ParallelFor owns the threads it was given; a ParallelFor called
/// from inside one of its workers (the Jacobian of a finder run by a sweep's thread) runs on
/// that worker, one index after the other. So a sweep on 4 threads whose finder asks for 4
/// Jacobian threads uses 4 threads, not 16, and its results do not depend on the nesting.
///
/// Exceptions. Work that throws does not end the process: the workers stop taking new indices
/// as soon as one has thrown, and once all have stopped the exception of the lowest-numbered
/// worker that threw is rethrown on the calling thread.

#include <functional>

namespace poincare {
namespace internal {

/// The number of threads a tool uses for `requested` (0: std::thread::hardware_concurrency(),
/// at least 1) and `num_items` items (never more threads than items; at least 1).
int ResolveThreadCount(int requested, long long num_items);

/// True on a thread that is running a ParallelFor's work (where a nested ParallelFor runs
/// serially).
bool InParallelWork();

/// Runs work(i) for i in [0, n) on up to `num_threads` threads (the caller's thread is one of
/// them), each thread taking the indices t, t + T, t + 2T, ... (T the thread count). Serial,
/// in index order, when num_threads <= 1, n <= 1 or inside another ParallelFor's work.
/// @throws what the work threw first (see the file comment).
void ParallelFor(long long n, int num_threads, const std::function<void(long long)>& work);

}  // namespace internal
}  // namespace poincare
