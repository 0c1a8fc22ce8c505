#pragma once
// Contiguous blocks of a loop, one per thread, whose partial results are combined in block order:
// the result is deterministic for a given thread count. On one thread the loop runs in order on
// the calling thread, so a sum that starts from zero and adds the one block's partial sum has the
// bits of the plain serial loop (0 + x = x).
#include <cstddef>
#include <exception>
#include <vector>

namespace blastgran {

/// First index of block t of `threads` over [0, n).
inline std::size_t block_begin(std::size_t n, int t, int threads) {
  return n * std::size_t(t) / std::size_t(threads);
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

}  // namespace blastgran
