// numpy <-> engine types. Bad arrays throw std::invalid_argument (ValueError)
// naming the argument, its shape or dtype; values are checked where the engine
// would not check them itself.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "coexplore/base/allocation.h"
#include "coexplore/python/bindings.h"

namespace coexplore::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// Whether `a` holds values of type T in any byte order: dtype objects are
// compared by kind and size, since an unpickled or byte-swapped float32 array
// has a dtype equal to, but not the same object as, numpy's float32.
template <typename T>
bool holds(const py::array& a) {
  return a.dtype().kind() == py::dtype::of<T>().kind() && a.dtype().itemsize() == py::ssize_t(sizeof(T));
}

// Raises what `e` (numpy's failure to convert or copy `what`) stands for as a
// one-line error naming the argument: MemoryError stays MemoryError, any other
// Exception becomes a ValueError; KeyboardInterrupt and the like pass through.
[[noreturn]] void conversion_failed(py::error_already_set& e, const char* what) {
  if (!e.matches(PyExc_Exception)) throw;
  std::string reason = py::str(e.value()).cast<std::string>();
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  if (e.matches(PyExc_MemoryError)) raise_memory_error(fmt::format("{}: out of memory ({})", what, reason));
  throw std::invalid_argument(fmt::format("{}: not an array of numbers ({})", what, reason));
}

// A real-valued array of `shape` as float64 (C order).
py::array_t<double, py::array::c_style> real_array(py::handle obj, const char* what,
                                                   std::initializer_list<py::ssize_t> shape) {
  const py::array a = as_array(obj, what);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw std::invalid_argument(fmt::format("{}: expected real numbers, got dtype {}", what, dtype_text(a)));
  }
  bool ok = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t i = 0; ok && i < shape.size(); ++i) ok = a.shape(static_cast<py::ssize_t>(i)) == shape.begin()[i];
  if (!ok) {
    std::string want = "(";
    for (size_t i = 0; i < shape.size(); ++i) want += (i ? ", " : "") + std::to_string(shape.begin()[i]);
    throw std::invalid_argument(
        fmt::format("{}: expected shape {}{}, got {}", what, want, shape.size() == 1 ? ",)" : ")", shape_text(a)));
  }
  return c_array<double>(a, what);
}

Eigen::Isometry3d pose_from(const double* m, const char* what) {
  Eigen::Matrix4d mat;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) mat(r, c) = m[4 * r + c];
  if (!mat.allFinite()) throw std::invalid_argument(fmt::format("{}: the pose is not finite", what));
  if (mat.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
    throw std::invalid_argument(fmt::format("{}: the bottom row of the pose is ({}, {}, {}, {}), not (0, 0, 0, 1)",
                                            what, mat(3, 0), mat(3, 1), mat(3, 2), mat(3, 3)));
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.matrix() = mat;
  check_rigid_pose(pose, what);
  return pose;
}

}  // namespace

[[noreturn]] void raise_memory_error(const std::string& message) {
  PyErr_SetString(PyExc_MemoryError, message.c_str());
  throw py::error_already_set();
}

py::array as_array(py::handle obj, const char* what) {
  // py::array::ensure would hand back a null array and drop numpy's error.
  try {
    return py::array(py::reinterpret_borrow<py::object>(obj));
  } catch (py::error_already_set& e) {
    conversion_failed(e, what);
  }
}

template <class T>
py::array_t<T, py::array::c_style> c_array(const py::array& a, const char* what) {
  try {
    return py::array_t<T, py::array::c_style | py::array::forcecast>(a);
  } catch (py::error_already_set& e) {
    conversion_failed(e, what);
  }
}
template py::array_t<double, py::array::c_style> c_array<double>(const py::array&, const char*);

Eigen::Isometry3d to_pose(py::handle obj, const char* what) {
  return pose_from(real_array(obj, what, {4, 4}).data(), what);
}

std::vector<Eigen::Isometry3d> to_poses(py::handle obj, const char* what) {
  py::array a = as_array(obj, what);
  if (a.ndim() != 3 || a.shape(1) != 4 || a.shape(2) != 4) {
    throw std::invalid_argument(fmt::format("{}: expected shape (K, 4, 4), got {}", what, shape_text(a)));
  }
  const auto k = a.shape(0);
  const auto d = real_array(a, what, {k, 4, 4});
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(static_cast<size_t>(k));
  for (py::ssize_t i = 0; i < k; ++i) {
    const std::string name = fmt::format("{}[{}]", what, i);
    poses.push_back(pose_from(d.data() + 16 * i, name.c_str()));
  }
  return poses;
}

py::array pose_array(const Eigen::Isometry3d& pose) {
  py::array_t<double> a({4, 4});
  auto w = a.mutable_unchecked<2>();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) w(r, c) = pose.matrix()(r, c);
  return a;
}

py::array vec3_array(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  std::copy(v.data(), v.data() + 3, a.mutable_data());
  return a;
}

Eigen::Vector3d to_vec3(py::handle obj, const char* what) {
  const auto a = real_array(obj, what, {3});
  const Eigen::Vector3d v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite()) throw std::invalid_argument(fmt::format("{}: ({}, {}, {}) is not finite", what, v.x(), v.y(), v.z()));
  return v;
}

Points::Points(py::handle obj, const char* what) {
  array_ = as_array(obj, what);
  if (array_.ndim() != 2 || array_.shape(1) != 3) {
    throw std::invalid_argument(fmt::format("{}: expected shape (N, 3), got {}", what, shape_text(array_)));
  }
  const size_t n = static_cast<size_t>(array_.shape(0));
  if (!holds<float>(array_) && !holds<double>(array_)) {
    throw std::invalid_argument(fmt::format("{}: expected float32 or float64, got dtype {}", what, dtype_text(array_)));
  }
  const bool aligned = reinterpret_cast<uintptr_t>(array_.data()) % alignof(float) == 0;
  // Only numpy's native float32 itself can be read in place.
  const bool native_f32 = array_.dtype().is(py::dtype::of<float>());
  if (native_f32 && aligned && (array_.flags() & py::array::c_style)) {
    // An N x 3 C-contiguous float32 array is N packed Vector3f: no copy.
    span_ = {reinterpret_cast<const Eigen::Vector3f*>(array_.data()), n};
    return;
  }
  const auto d = c_array<double>(array_, what);
  naming_out_of_memory([&] { return fmt::format("a float32 copy of {} ({} points)", what, n); },
                       [&] { copy_.resize(n); });
  for (size_t i = 0; i < n; ++i) copy_[i] = Eigen::Vector3d(d.data()[3 * i], d.data()[3 * i + 1], d.data()[3 * i + 2]).cast<float>();
  span_ = copy_;
}

DepthImage to_depth(py::handle obj, const PyCamera& camera, const char* what) {
  const py::array a = as_array(obj, what);
  const Intrinsics& k = camera.camera.intrinsics();
  if (a.ndim() != 2 || a.shape(0) != k.height || a.shape(1) != k.width) {
    throw std::invalid_argument(
        fmt::format("{}: expected shape ({}, {}) (height, width of the camera), got {}", what, k.height, k.width,
                    shape_text(a)));
  }
  DepthImage image{k.width, k.height, filled_vector(static_cast<size_t>(k.width) * k.height, 0.0f, what)};
  if (holds<uint16_t>(a)) {
    // As the depth-PNG reader converts: float(units * scale).
    const auto u = c_array<uint16_t>(a, what);
    for (size_t i = 0; i < image.depth.size(); ++i)
      image.depth[i] = static_cast<float>(u.data()[i] * camera.depth_scale);
  } else if (holds<float>(a)) {
    const auto f = c_array<float>(a, what);
    std::copy(f.data(), f.data() + image.depth.size(), image.depth.begin());
    // NaN and 0 are "no return", as a depth image's pixels are read; any
    // other value must be a range.
    for (size_t i = 0; i < image.depth.size(); ++i) {
      const float v = image.depth[i];
      if (std::isinf(v) || v < 0.0f) {
        throw std::invalid_argument(fmt::format("{}: pixel (row {}, column {}) is {} m: expected a depth >= 0 (0 or "
                                                "NaN: no return)",
                                                what, i / k.width, i % k.width, v));
      }
    }
  } else {
    throw std::invalid_argument(
        fmt::format("{}: expected uint16 (units of depth_scale) or float32 (metres), got dtype {}", what, dtype_text(a)));
  }
  return image;
}

py::array depth_array(const DepthImage& image) {
  py::array_t<float> a({image.height, image.width});
  std::copy(image.depth.begin(), image.depth.end(), a.mutable_data());
  return a;
}

template <class T>
py::array grid_view(const T* data, const Eigen::Vector3i& dims, py::handle base) {
  const py::ssize_t s = sizeof(T);
  py::array a(py::dtype::of<T>(), {py::ssize_t(dims.x()), py::ssize_t(dims.y()), py::ssize_t(dims.z())},
              {s, s * dims.x(), s * dims.x() * dims.y()}, data, base);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}
template py::array grid_view<float>(const float*, const Eigen::Vector3i&, py::handle);
template py::array grid_view<bool>(const bool*, const Eigen::Vector3i&, py::handle);

template <class T>
py::array grid_array(const std::vector<T>& values, const Eigen::Vector3i& dims) {
  const py::ssize_t s = sizeof(T);
  py::array_t<T> a({py::ssize_t(dims.x()), py::ssize_t(dims.y()), py::ssize_t(dims.z())},
                   {s, s * dims.x(), s * dims.x() * dims.y()});
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}
template py::array grid_array<uint8_t>(const std::vector<uint8_t>&, const Eigen::Vector3i&);

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default: return py::none();  // binary and discarded values: the engine writes neither
  }
}

std::string to_path(py::handle obj) {
  std::string path;
  if (py::isinstance<py::str>(obj)) {
    path = obj.cast<std::string>();
  } else {
    const py::object os = py::module_::import("os");
    path = os.attr("fspath")(obj).cast<std::string>();  // TypeError for anything but a path
  }
  // The C++ side would read the path only up to the NUL: another file.
  if (const size_t nul = path.find('\0'); nul != std::string::npos) {
    throw std::invalid_argument(fmt::format("path '{}' holds a NUL byte at {}", path.substr(0, nul), nul));
  }
  return path;
}

namespace {

// The name of obj's type, for messages.
std::string type_name(py::handle obj) { return py::str(py::type::of(obj).attr("__name__")).cast<std::string>(); }

// repr(obj) for a message, cut to 60 characters; one that fails (a raising
// __repr__, an int too long for str) is named by its type.
std::string shown(py::handle obj) {
  try {
    std::string r = py::repr(obj).cast<std::string>();
    return r.size() > 60 ? r.substr(0, 57) + "..." : r;
  } catch (const std::exception&) {  // Python's error, or a repr that is no UTF-8 (a lone surrogate)
    return "an unprintable " + type_name(obj);
  }
}

// obj as a Python int: Python's and numpy's integers, not bools (True as a
// count or seed is a slip) and not arrays of several values.
py::object integer_of(py::handle obj, const char* what, const std::string& expected) {
  const bool is_bool = PyBool_Check(obj.ptr()) || py::isinstance(obj, py::module_::import("numpy").attr("bool_"));
  if (!is_bool && PyIndex_Check(obj.ptr())) {
    if (PyObject* index = PyNumber_Index(obj.ptr())) return py::reinterpret_steal<py::object>(index);
    // An array of several values raises TypeError; anything else (a
    // KeyboardInterrupt in __index__, say) goes on as it is.
    if (!PyErr_ExceptionMatches(PyExc_TypeError)) throw py::error_already_set();
    PyErr_Clear();
  }
  throw std::invalid_argument(fmt::format("{}: expected {}, got {} ({})", what, expected, shown(obj), type_name(obj)));
}

}  // namespace

uint64_t to_seed(py::handle obj, const char* what) {
  const py::object index = integer_of(obj, what, "an int >= 0");
  const unsigned long long v = PyLong_AsUnsignedLongLong(index.ptr());
  if (v == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();  // negative or too large
    throw std::invalid_argument(fmt::format("{}: expected an int in [0, 2^64), got {}", what, shown(obj)));
  }
  return v;
}

int to_int(py::handle obj, const char* what) {
  const py::object index = integer_of(obj, what, "an int");
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (overflow != 0 || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
    throw std::invalid_argument(
        fmt::format("{}: expected an int in [-2^31, 2^31), got {}", what, shown(obj)));
  }
  return static_cast<int>(v);
}

}  // namespace coexplore::python
