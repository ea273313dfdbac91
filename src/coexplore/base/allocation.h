#pragma once
// Allocation failures that say what ran out: a std::bad_alloc whose message
// names the array and its size, so the CLI's one-line error and Python's
// MemoryError (pybind11 keeps what()) tell the user which setting to shrink.

#include <cstddef>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace coexplore {

/// std::bad_alloc with a message.
class OutOfMemory : public std::bad_alloc {
 public:
  explicit OutOfMemory(std::string message) : message_(std::move(message)) {}
  const char* what() const noexcept override { return message_.c_str(); }

 private:
  std::string message_;
};

/// Throws OutOfMemory: "out of memory for <what>: <count> x <element_bytes> bytes (<GB>)".
[[noreturn]] void throw_out_of_memory(std::string_view what, size_t count, size_t element_bytes);
/// Throws OutOfMemory: "out of memory for <what>".
[[noreturn]] void throw_out_of_memory(std::string_view what);

/// f(), where a plain std::bad_alloc (or std::length_error) from it becomes
/// OutOfMemory naming `what`; an OutOfMemory passes through. For the places
/// whose many buffers share one size setting, such as a camera's pixels.
template <class F>
decltype(auto) naming_out_of_memory(std::string_view what, F&& f) {
  try {
    return f();
  } catch (const OutOfMemory&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(what);
  } catch (const std::length_error&) {
    throw_out_of_memory(what);
  }
}

/// std::vector<T>(count, value), throwing OutOfMemory naming `what` when it cannot be allocated.
template <class T>
std::vector<T> filled_vector(size_t count, const T& value, std::string_view what) {
  try {
    return std::vector<T>(count, value);
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(what, count, sizeof(T));
  } catch (const std::length_error&) {
    throw_out_of_memory(what, count, sizeof(T));
  }
}

}  // namespace coexplore
