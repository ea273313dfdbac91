#pragma once
// Allocation failures that say what ran out: a std::bad_alloc whose message
// names the array and its size, so the CLI's one-line error and Python's
// MemoryError (pybind11 keeps what()) tell the user which setting to shrink.

#include <cstddef>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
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

/// "<what>: <count> x <element_bytes> bytes (<GB>)", the size part of the message.
std::string counted_bytes(std::string_view what, size_t count, size_t element_bytes);
/// Throws OutOfMemory: "out of memory for <what>: <count> x <element_bytes> bytes (<GB>)".
[[noreturn]] void throw_out_of_memory(std::string_view what, size_t count, size_t element_bytes);
/// Throws OutOfMemory: "out of memory for <what>".
[[noreturn]] void throw_out_of_memory(std::string_view what);

namespace allocation_detail {
// `what` as text: a string, or a callable that makes one, so that a message
// is formatted only when an allocation fails (some callers run every frame).
template <class What>
std::string text_of(const What& what) {
  if constexpr (std::is_invocable_v<const What&>) {
    return std::string(what());
  } else {
    return std::string(what);
  }
}
}  // namespace allocation_detail

/// f(), where a plain std::bad_alloc (or std::length_error) from it becomes
/// OutOfMemory naming `what` (a string, or a callable giving one); an
/// OutOfMemory passes through. For the places whose many buffers share one
/// size setting, such as a camera's pixels.
template <class What, class F>
decltype(auto) naming_out_of_memory(const What& what, F&& f) {
  try {
    return f();
  } catch (const OutOfMemory&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw_out_of_memory(allocation_detail::text_of(what));
  } catch (const std::length_error&) {
    throw_out_of_memory(allocation_detail::text_of(what));
  }
}

/// std::vector<T>(count, value), throwing OutOfMemory naming `what` (a string,
/// or a callable giving one) and the size when it cannot be allocated.
template <class T, class What>
std::vector<T> filled_vector(size_t count, const T& value, const What& what) {
  return naming_out_of_memory([&] { return counted_bytes(allocation_detail::text_of(what), count, sizeof(T)); },
                              [&] { return std::vector<T>(count, value); });
}

}  // namespace coexplore
