#pragma once
// Contiguous blocks of a loop, one per thread, whose partial results are combined in block order:
// the result is deterministic for a given thread count. On one thread the loop runs in order on
// the calling thread, so a sum that starts from zero and adds the one block's partial sum has the
// bits of the plain serial loop (0 + x = x).
#include <algorithm>
#include <cstddef>
#include <exception>
#include <span>
#include <utility>
#include <vector>

#ifdef BLASTGRAN_HAVE_OPENMP
#include <omp.h>
#endif

namespace blastgran {

/// The threads a `requested` count means: itself if positive, else all the runtime offers (1
/// without OpenMP).
inline int resolved_threads(int requested) {
#ifdef BLASTGRAN_HAVE_OPENMP
  return requested > 0 ? requested : std::max(1, omp_get_max_threads());
#else
  (void)requested;
  return 1;
#endif
}

/// The size of the calling thread's team and its rank in it (1 and 0 outside a parallel region or
/// without OpenMP): a region's threads take every team-th block.
inline int team_size() {
#ifdef BLASTGRAN_HAVE_OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
inline int team_rank() {
#ifdef BLASTGRAN_HAVE_OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

/// First index of block t of `threads` over [0, n).
inline std::size_t block_begin(std::size_t n, int t, int threads) {
  return n * std::size_t(t) / std::size_t(threads);
}

/// Boundaries b[0] = 0 <= b[1] <= ... <= b[threads] = n of contiguous blocks over the items of
/// `cost` (n = cost.size(), each cost >= 0) such that block t starts at the first item whose
/// cumulative cost before it reaches t / threads of the total: equal work where the items' costs
/// differ (a blast wave's contacts crowd one end of a cell-ordered grain list). Only the costs
/// decide, so the split is deterministic. Costs all zero give the even split of block_begin.
inline std::vector<std::size_t> balanced_blocks(std::span<const double> cost, int threads) {
  threads = threads < 1 ? 1 : threads;
  const std::size_t n = cost.size();
  double total = 0.0;
  for (double c : cost) total += c;
  std::vector<std::size_t> bounds(std::size_t(threads) + 1, n);
  bounds[0] = 0;
  if (!(total > 0.0)) {
    for (int t = 1; t < threads; ++t) bounds[std::size_t(t)] = block_begin(n, t, threads);
    return bounds;
  }
  double before = 0.0;  // cost of items [0, i)
  std::size_t i = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = total * double(t) / double(threads);
    while (i < n && before + cost[i] <= target) before += cost[i++];
    // Item i straddles the target: it goes to the side that leaves the smaller excess.
    if (i < n && target - before > before + cost[i] - target) before += cost[i++];
    bounds[std::size_t(t)] = i;
  }
  return bounds;
}

/// Calls part(begin, end) on the blocks of [0, n), one per thread, and returns their results in
/// block order. `part` must only read shared state, or write what its own block owns. An exception
/// cannot leave a parallel region: the first block's (in block order) is rethrown after it, which
/// for a part that stops at its first bad index is the error of the serial loop.
template <class Result, class Part>
std::vector<Result> map_blocks(std::size_t n, int threads, Part&& part) {
  threads = threads < 1 ? 1 : threads;
  std::vector<Result> results(static_cast<std::size_t>(threads));
  std::vector<std::exception_ptr> errors(static_cast<std::size_t>(threads));
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (threads > 1)
  for (int t = 0; t < threads; ++t) {
    try {
      results[std::size_t(t)] = part(block_begin(n, t, threads), block_begin(n, t + 1, threads));
    } catch (...) {
      errors[std::size_t(t)] = std::current_exception();
    }
  }
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
  return results;
}

/// The blocks' lists joined in block order (a single block's is moved).
template <class T>
std::vector<T> joined(std::vector<std::vector<T>> blocks) {
  if (blocks.size() == 1) return std::move(blocks.front());
  std::vector<T> out;
  for (auto& block : blocks) out.insert(out.end(), block.begin(), block.end());
  return out;
}

}  // namespace blastgran
