#include "cermet/mca/state.hpp"

namespace cermet::mca {

void AutomatonArrays::resize(std::size_t n) {
  for_each_field([n](const char*, auto& v, auto initial) { v.assign(n, initial); });
}

void PairArrays::resize(std::size_t n) {
  for_each_field([n](const char*, auto& v, auto initial) { v.assign(n, initial); });
}

}  // namespace cermet::mca
