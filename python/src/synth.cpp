// synth: the built-in synthetic data set (motionsim/synth/synthetic_dataset.h).

#include "bindings.h"
#include "motionsim/jobs/synth_job.h"

namespace motionsim::python {

void bind_synth(py::module_& module) {
  module.def(
      "synth",
      [](py::object out_dir, int movements, int takes, int frames, double fps, std::uint64_t seed) {
        SynthRequest request;
        request.out_dir = to_path(out_dir);
        request.synth.movements = movements;
        request.takes = takes;
        request.synth.frames = frames;
        request.synth.fps = fps;
        request.synth.seed = seed;
        SynthReport report;
        {
          py::gil_scoped_release release;
          report = run_synth(request);
        }
        // The document of motionsim synth --json, less the options echoed back.
        const py::dict document = json_value(synth_report_json(report)).cast<py::dict>();
        py::dict out;
        for (const char* key : {"out_dir", "manifest", "takes"}) out[key] = document[key];
        return out;
      },
      py::arg("out_dir"), py::arg("movements") = SynthOptions{}.movements,
      py::arg("takes") = SynthOptions{}.takes, py::arg("frames") = SynthOptions{}.frames,
      py::arg("fps") = SynthOptions{}.fps, py::arg("seed") = SynthOptions{}.seed, R"doc(
Write the built-in synthetic data set, as ``motionsim synth``: several takes
of each synthetic movement, varied as repeated performances vary, with each
take's exact time map to the movement's canonical timing as ground truth.

Writes <Movement>_<NN>.bvh and <Movement>_<NN>.warp.json per take and
manifest.json into out_dir (created if missing; only these names are
written). The same options give identical files.

Parameters
----------
out_dir : path
movements : int, 1..32
takes : int, takes per movement, 1..10000
frames : int, canonical frames per take (each take varies by +-15%), 10..100000
fps : float, (0, 1000]
seed : int

Returns
-------
dict
    {'out_dir', 'manifest', 'takes': [{'movement', 'take', 'bvh', 'warp', 'frames'}, ...]}

Raises
------
UsageError
    An option out of range.
OutputError
    The folder cannot be created or written.
)doc");
}

}  // namespace motionsim::python
