// synth: the built-in synthetic data set (motionsim/synth/synthetic_dataset.h).

#include "bindings.h"
#include "motionsim/synth/synthetic_dataset.h"

namespace motionsim::python {

void bind_synth(py::module_& module) {
  module.def(
      "synth",
      [](py::object out_dir, int movements, int takes, int frames, double fps, std::uint64_t seed) {
        SynthOptions options;
        options.movements = movements;
        options.takes = takes;
        options.frames = frames;
        options.fps = fps;
        options.seed = seed;
        const std::string dir = to_path(out_dir);
        SynthDatasetSummary summary;
        {
          py::gil_scoped_release release;
          validate_synth_options(options);
          summary = write_synthetic_dataset(options, dir);
        }
        py::dict out;
        out["out_dir"] = summary.out_dir;
        out["manifest"] = summary.manifest_path;
        py::list list;
        for (const SynthWrittenTake& take : summary.takes) {
          py::dict d;
          d["movement"] = take.movement_name;
          d["take"] = take.take;
          d["bvh"] = take.bvh_path;
          d["warp"] = take.warp_path;
          d["frames"] = take.frame_count;
          list.append(d);
        }
        out["takes"] = list;
        return out;
      },
      py::arg("out_dir"), py::arg("movements") = SynthOptions{}.movements, py::arg("takes") = 3,
      py::arg("frames") = 300, py::arg("fps") = 120.0, py::arg("seed") = 1, R"doc(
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
