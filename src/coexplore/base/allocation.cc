#include "coexplore/base/allocation.h"

#include <fmt/format.h>

namespace coexplore {

std::string counted_bytes(std::string_view what, size_t count, size_t element_bytes) {
  return fmt::format("{}: {} x {} bytes ({:.3g} GB)", what, count, element_bytes,
                     double(count) * double(element_bytes) / 1e9);
}

void throw_out_of_memory(std::string_view what, size_t count, size_t element_bytes) {
  throw_out_of_memory(counted_bytes(what, count, element_bytes));
}

void throw_out_of_memory(std::string_view what) { throw OutOfMemory(fmt::format("out of memory for {}", what)); }

}  // namespace coexplore
