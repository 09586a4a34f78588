#include "semex/io/stamp_association.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace semex {

std::vector<std::optional<std::size_t>> associate_stamps(std::span<const double> master,
                                                         std::span<const double> other,
                                                         double max_difference) {
  struct Candidate {
    double difference;
    std::size_t master;
    std::size_t other;
  };
  const double limit = max_difference + kStampSlack;
  std::vector<Candidate> candidates;
  for (std::size_t i = 0; i < master.size(); ++i) {
    // Only the stamps inside [t - limit, t + limit] can pair with t.
    auto it = std::lower_bound(other.begin(), other.end(), master[i] - limit);
    for (; it != other.end() && *it <= master[i] + limit; ++it) {
      candidates.push_back({std::abs(*it - master[i]), i,
                            static_cast<std::size_t>(std::distance(other.begin(), it))});
    }
  }
  // Closest pairs first; ties broken by position so the result does not depend on the sort.
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.difference, a.master, a.other) < std::tie(b.difference, b.master, b.other);
  });
  std::vector<std::optional<std::size_t>> match(master.size());
  std::vector<bool> other_used(other.size(), false);
  for (const Candidate& c : candidates) {
    if (match[c.master] || other_used[c.other]) continue;
    match[c.master] = c.other;
    other_used[c.other] = true;
  }
  return match;
}

}  // namespace semex
