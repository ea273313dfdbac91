// The `coexplore` Python module: the engine, the map, the objectives and the
// simulator from numpy. Errors keep the C++ one-line message: a bad argument
// (std::invalid_argument, e.g. a wrong shape or dtype, a non-finite value, a
// pose that is not rigid, a bad config key) is a ValueError, anything else
// (std::logic_error, std::runtime_error) a RuntimeError, and an allocation that
// fails a MemoryError (the large ones, sized by the map or the camera, name
// what ran out: base/allocation.h).
#include "coexplore/python/bindings.h"

PYBIND11_MODULE(coexplore, m) {
  namespace cp = coexplore::python;
  m.doc() =
      "coexplore: collaborative human-robot exploration. A human's depth view marks a region of interest "
      "in a 3D occupancy map; an aerial robot plans motion primitives scored by CSQMI, ROI-CSQMI or OAVI. "
      "Explorer is the engine; Map gives numpy views of its map; World and run_trial are the simulator.";
  m.attr("__version__") = COEXPLORE_VERSION;
  // std::logic_error (a call out of order) is a RuntimeError, std::invalid_argument
  // a ValueError (pybind11's own rule, which this keeps explicit).
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const std::logic_error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  cp::bind_config(m);
  cp::bind_map(m);
  cp::bind_engine(m);
  cp::bind_objective(m);
  cp::bind_sim(m);
}
