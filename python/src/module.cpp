// motionsim._core: the C++ library for Python, one binding file per library
// module. motionsim/__init__.py re-exports it; motionsim/_core.pyi types it.

#include "bindings.h"
#include "motionsim/version.h"

PYBIND11_MODULE(_core, m) {
  namespace python = motionsim::python;
  m.doc() = "motionsim's C++ library: see help(motionsim).";
  m.attr("__version__") = std::string(motionsim::kVersion);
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
  // The search module (issue 11: the library index and search), private
  // pieces for motionsim.distributed so far.
  python::bind_search(m);
  python::bind_retrieval(m);
}
