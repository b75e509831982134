// motionsim._core: the C++ library for Python, one binding file per library
// module. motionsim/__init__.py re-exports it; motionsim/_core.pyi types it.

#include "bindings.h"

#ifndef MOTIONSIM_VERSION
#error "MOTIONSIM_VERSION must be defined by the build"
#endif

PYBIND11_MODULE(_core, m) {
  namespace python = motionsim::python;
  m.doc() = "motionsim's C++ library: see help(motionsim).";
  m.attr("__version__") = MOTIONSIM_VERSION;
  // Classes first: later files add methods to them.
  python::bind_errors(m);
  python::bind_core(m);
  python::bind_io(m);
  python::bind_skeleton(m);
  python::bind_correlation(m);
  python::bind_metrics(m);
  python::bind_warp(m);
  python::bind_eval(m);
  python::bind_report(m);
  python::bind_synth(m);
  // The index and search modules (issue 11) get index.cpp and search.cpp
  // here: python::bind_index(m); python::bind_search(m); declared in
  // bindings.h, listed in python/CMakeLists.txt, re-exported by __init__.py
  // and typed in _core.pyi.
}
