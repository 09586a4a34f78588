#pragma once
// Class log-likelihood rows for the map tests, written as the probabilities they stand for.

#include <cmath>
#include <initializer_list>

#include "semex/mapping/semantic_node.hpp"

namespace semex::test {

// {0.7, 0.2, 0.1} -> {log 0.7, log 0.2, log 0.1, 0, ...}.
[[nodiscard]] inline ClassArray log_of(std::initializer_list<float> p) {
  ClassArray l{};
  int k = 0;
  for (float v : p) l[static_cast<std::size_t>(k++)] = std::log(v);
  return l;
}

}  // namespace semex::test
