// Library-internal: the one way libtorrt splits a pass over many items between threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace torrt::detail {

/// Threads for a pass over `n` items: two (fewer if the machine has one core) from `min_items` on,
/// one below, where starting a thread costs more than it saves.
inline unsigned passThreads(std::size_t n, std::size_t min_items) {
  return n >= min_items ? std::max(1u, std::min(2u, std::thread::hardware_concurrency())) : 1u;
}

/// The half-open share [lo, hi) of `n` items that thread `t` of `threads` takes.
struct Share {
  std::size_t lo, hi;
};
inline Share shareOf(std::size_t n, unsigned t, unsigned threads) { return {n * t / threads, n * (t + 1) / threads}; }

/// Calls f(t) for t = 0 .. threads - 1, t = 0 on the calling thread, and returns when all have
/// ended. An exception thrown by any call is rethrown here (the first one, by thread number).
template <class F>
void runThreads(unsigned threads, F&& f) {
  std::vector<std::exception_ptr> failed(threads);
  const auto guarded = [&](unsigned t) {
    try {
      f(t);
    } catch (...) {
      failed[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  std::vector<unsigned> here = {0};  // the shares run on this thread (also any no thread could start for)
  for (unsigned t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(guarded, t);
    } catch (const std::system_error&) {
      here.push_back(t);
    }
  }
  if (threads > 0)
    for (unsigned t : here) guarded(t);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
}

/// Per-cell maxima over n items on `threads` threads: raise(cells, lo, hi) raises `cells` over
/// the items [lo, hi). Thread 0 raises `into` itself, each other thread a copy of its size filled
/// with `floor`, and the copies are merged into `into` cell by cell (max gives the same cells for
/// any split).
template <class T, class Raise>
void maxOverShares(std::vector<T>& into, T floor, std::size_t n, unsigned threads, Raise&& raise) {
  std::vector<std::vector<T>> others(threads > 0 ? threads - 1 : 0);
  runThreads(threads, [&](unsigned t) {
    const Share s = shareOf(n, t, threads);
    if (t == 0) return raise(into, s.lo, s.hi);
    others[t - 1].assign(into.size(), floor);
    raise(others[t - 1], s.lo, s.hi);
  });
  for (const std::vector<T>& other : others)
    for (std::size_t c = 0; c < into.size(); ++c) into[c] = std::max(into[c], other[c]);
}

}  // namespace torrt::detail
