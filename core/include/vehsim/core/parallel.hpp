// Independent tasks on several threads with results in task order, so that what a caller sees
// does not depend on the number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <optional>
#include <thread>
#include <vector>

namespace vehsim {

/// Threads a machine offers (at least 1): the default of every --jobs.
inline int hardware_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

/// Calls task(k) for k = 0 .. n - 1 on up to `jobs` threads (the calling thread among them) and
/// returns the results in k order. Tasks must be independent: each touches only what it owns or
/// only reads what they share. When tasks throw, every task still runs (none is cut short) and
/// the exception of the lowest k is rethrown, the one a single thread would have met first.
template <class T>
std::vector<T> parallel_map(std::size_t n, int jobs, const std::function<T(std::size_t)>& task) {
  std::vector<std::optional<T>> out(n);
  std::vector<std::exception_ptr> failed(n);
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < n;) {
      try {
        out[k].emplace(task(k));
      } catch (...) {
        failed[k] = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, jobs)));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : failed)
    if (e) std::rethrow_exception(e);
  std::vector<T> results;
  results.reserve(n);
  for (std::optional<T>& r : out) results.push_back(std::move(*r));
  return results;
}

}  // namespace vehsim
