// The last few values a thread made, found again by their inputs: for results that depend on
// their inputs alone and are asked for again and again with the same ones (a smoother's
// factorisation, a smoothed profile, a wheelset's prepared geometry). Each thread keeps its own,
// so there is no lock, and a value found is bit-identical to one made again.
#pragma once

#include <cstddef>
#include <vector>

namespace wheelwear {

// The first of the thread's kept entries for which `matches(entry)` holds, else `make()`, which
// is then kept in place of the oldest when `kKept` are. The reference holds until the thread's
// next call from the same site: copy what is kept beyond it. Each call site (its lambdas' types)
// has its own entries.
template <typename Entry, std::size_t kKept, typename Matches, typename Make>
const Entry& KeptPerThread(Matches matches, Make make) {
  static_assert(kKept > 0);
  thread_local std::vector<Entry> kept;
  for (const Entry& e : kept) {
    if (matches(e)) return e;
  }
  if (kept.size() == kKept) kept.erase(kept.begin());
  kept.push_back(make());
  return kept.back();
}

}  // namespace wheelwear
