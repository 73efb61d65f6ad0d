// torrt._torrt: the Python bindings of the pipeline torrt_plan and torrt_fly run
// (load / analyse / plan / smooth / fly), over the public C++ API only. The package torrt
// (python/torrt/__init__.py) re-exports everything; docs/python.md is the user's guide.
//
// Frames: every coordinate in and out is in the map file's frame [m]; maps with a local offset
// (UTM) are converted here, as torrt_plan does. The GIL is released while the library works.
#include "bindings.hpp"

using namespace torrt_py;

PYBIND11_MODULE(_torrt, m) {
  m.doc() = "torrt: certified target-oriented RRT path planning on point-cloud maps (C++ bindings).";

  // ---- exceptions
  py::object runtime_error = py::reinterpret_borrow<py::object>(PyExc_RuntimeError);
  g_error = makeException(m, "Error", py::make_tuple(runtime_error),
                          "Base of every error torrt raises on purpose; the message is the CLI's one line.");
  py::object error = py::reinterpret_borrow<py::object>(g_error);
  g_invalid_argument =
      makeException(m, "InvalidArgument", py::make_tuple(error, py::reinterpret_borrow<py::object>(PyExc_ValueError)),
                    "A parameter is out of its domain, or start/goal is not free "
                    "(torrt_plan exit code 2, usage_error).");
  g_io_error = makeException(m, "IoError", py::make_tuple(error, py::reinterpret_borrow<py::object>(PyExc_OSError)),
                             "A file is missing, unreadable or malformed (exit code 3, file_error).");
  g_map_error =
      makeException(m, "MapError", py::make_tuple(error), "The map has no usable points (exit code 3, file_error).");
  py::object map_error = py::reinterpret_borrow<py::object>(g_map_error);
  g_map_unusable = makeException(m, "MapUnusable", py::make_tuple(map_error),
                                 "The map analysis failed: density at or below min_density, or a ceiling "
                                 "below the floor (exit code 5, map_unusable).");
  g_internal_error = makeException(m, "InternalError", py::make_tuple(error),
                                   "A result failed its re-verification: a bug, please report (exit code 1).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidArgument& e) {
      PyErr_SetString(g_invalid_argument, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(g_io_error, e.what());
    } catch (const MapUnusable& e) {
      PyErr_SetString(g_map_unusable, e.what());
    } catch (const MapError& e) {
      PyErr_SetString(g_map_error, e.what());
    } catch (const InternalError& e) {
      PyErr_SetString(g_internal_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });

  bindMapAndPlan(m);
  bindFlight(m);

  m.attr("__version__") = "0.1.0";
}
