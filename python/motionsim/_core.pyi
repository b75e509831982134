# Type stubs of motionsim._core (the C++ extension). Kept in step with the
# bindings by python/tests/test_stubs.py.
from os import PathLike
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

_StrPath = Union[str, PathLike[str]]
_JointMap = Union[Mapping[str, str], _StrPath, None]
_Joints = Union[str, Sequence[str], None]
_Metrics = Union[str, Sequence[str], None]
_F64 = npt.NDArray[np.float64]

__version__: str
METRICS: Tuple[str, ...]
PAPER_JOINTS: Tuple[str, ...]

class Error(Exception):
    kind: str
    code: int
    field: Optional[str]
    path: Optional[str]
    line: Optional[int]
    reason: str

class InvalidArgumentError(Error, ValueError): ...
UsageError = InvalidArgumentError
class InvalidInputError(Error, ValueError): ...
class NotFoundError(InvalidInputError, FileNotFoundError): ...
class UnsupportedError(InvalidInputError): ...
class FormatError(InvalidInputError): ...
class ResourceLimitError(InvalidInputError): ...
class IncompatibleError(Error, ValueError): ...
class OutputError(Error, OSError): ...
class InternalError(Error, RuntimeError): ...

class Motion:
    @property
    def source(self) -> str: ...
    @property
    def path(self) -> Optional[str]: ...
    @property
    def fps(self) -> float: ...
    @property
    def frame_count(self) -> int: ...
    @property
    def joint_count(self) -> int: ...
    @property
    def duration(self) -> float: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def parents(self) -> npt.NDArray[np.int32]: ...
    @property
    def offsets(self) -> _F64: ...
    @property
    def rotations(self) -> _F64: ...
    @property
    def translations(self) -> _F64: ...
    @property
    def euler(self) -> Optional[_F64]: ...
    @property
    def euler_orders(self) -> list[str]: ...
    @property
    def joint_map(self) -> dict[str, str]: ...
    def global_positions(self) -> _F64: ...
    def root_relative_positions(self) -> _F64: ...
    def joint_resolution(self) -> dict[str, Any]: ...
    @staticmethod
    def from_arrays(
        joint_names: Sequence[str],
        parents: npt.ArrayLike,
        offsets: npt.ArrayLike,
        rotations: npt.ArrayLike,
        root_positions: Optional[npt.ArrayLike],
        fps: float,
        euler_orders: Union[str, Sequence[str], None] = None,
        *,
        translations: Optional[npt.ArrayLike] = None,
        euler: Optional[npt.ArrayLike] = None,
        joint_map: _JointMap = None,
        name: str = "Motion.from_arrays",
    ) -> Motion: ...

class DtwResult:
    @property
    def path(self) -> npt.NDArray[np.int64]: ...
    @property
    def total_cost(self) -> float: ...
    @property
    def input_frame_of_target(self) -> npt.NDArray[np.int32]: ...
    @property
    def stored_cells(self) -> int: ...
    @property
    def band_half_width(self) -> Optional[int]: ...

class Evaluation:
    @property
    def movements(self) -> list[dict[str, Any]]: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def metrics(self) -> list[str]: ...
    @property
    def metric_results(self) -> list[dict[str, Any]]: ...
    @property
    def bootstrap(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def utw_modes(self) -> list[str]: ...
    @property
    def seconds(self) -> float: ...
    @property
    def table1(self) -> list[dict[str, Any]]: ...
    @property
    def scores(self) -> list[dict[str, Any]]: ...
    @property
    def timing(self) -> list[dict[str, Any]]: ...
    @property
    def claims(self) -> list[dict[str, Any]]: ...
    def to_json(self) -> str: ...
    def markdown(self) -> str: ...
    def html(self) -> str: ...
    def write_report(self, dir: _StrPath) -> None: ...

def load(path: _StrPath, take: Optional[str] = None, joint_map: _JointMap = None) -> Motion: ...
def load_bytes(data: bytes, name: str, take: Optional[str] = None, joint_map: _JointMap = None) -> Motion: ...
def list_takes(path: _StrPath) -> list[dict[str, Any]]: ...
def save_bvh(motion: Motion, path: _StrPath) -> None: ...
def compare(
    a: Motion,
    b: Motion,
    metrics: _Metrics = None,
    warp: Literal["utw", "none", "dtw"] = "utw",
    utw: Literal["slerp", "euler"] = "slerp",
    joints: _Joints = None,
    band: Optional[float] = None,
) -> dict[str, Any]: ...
def score_pairs(
    motions: Sequence[Motion],
    pairs: npt.ArrayLike,
    metrics: _Metrics = None,
    warp: Literal["utw", "none", "dtw"] = "dtw",
    utw: Literal["slerp", "euler"] = "slerp",
    joints: _Joints = None,
    band: Optional[float] = None,
    threads: int = 0,
) -> _F64: ...
def pairwise(
    motions: Sequence[Motion],
    metric: str = "angular",
    queries: Optional[Sequence[Motion]] = None,
    warp: Literal["utw", "none", "dtw"] = "dtw",
    utw: Literal["slerp", "euler"] = "slerp",
    joints: _Joints = None,
    band: Optional[float] = None,
    symmetric: bool = True,
    threads: int = 0,
) -> _F64: ...
def align(
    input: Motion,
    target: Motion,
    band: Optional[float] = None,
    cost: Literal["angular", "position"] = "angular",
    joints: _Joints = None,
) -> Tuple[Motion, npt.NDArray[np.int64]]: ...
def dtw(cost_matrix: npt.ArrayLike, band: Optional[float] = None, max_cells: int = 268435456) -> DtwResult: ...
def lockstep_costs(
    a: Motion, b: Motion, cost: Literal["angular", "position"] = "angular", joints: _Joints = None
) -> _F64: ...
def resample(motion: Motion, frame_count: int, utw: Literal["slerp", "euler"] = "slerp") -> Motion: ...
@overload
def pearson(x: Sequence[float], y: Sequence[float]) -> float: ...
@overload
def pearson(x: npt.ArrayLike, y: npt.ArrayLike) -> Union[float, _F64]: ...
@overload
def spearman(x: Sequence[float], y: Sequence[float]) -> float: ...
@overload
def spearman(x: npt.ArrayLike, y: npt.ArrayLike) -> Union[float, _F64]: ...
@overload
def kendall(x: Sequence[float], y: Sequence[float]) -> float: ...
@overload
def kendall(x: npt.ArrayLike, y: npt.ArrayLike) -> Union[float, _F64]: ...
def evaluate(
    paths: Union[_StrPath, Sequence[_StrPath]],
    metrics: _Metrics = None,
    group: Optional[str] = None,
    utw: Literal["slerp", "euler", "both"] = "slerp",
    joints: _Joints = None,
    joint_map: _JointMap = None,
    band: Optional[float] = None,
    bootstrap: int = 1000,
    seed: int = 1,
    threads: int = 0,
    timing: bool = True,
    take: Optional[str] = None,
    labels: Optional[_StrPath] = None,
    label_column: str = "movement",
    ignore_unlabelled: bool = False,
    max_takes: int = 0,
) -> Evaluation: ...
def synth(
    out_dir: _StrPath, movements: int = 9, takes: int = 3, frames: int = 300, fps: float = 120.0, seed: int = 1
) -> dict[str, Any]: ...
def build_index(
    paths: Union[_StrPath, Sequence[_StrPath]],
    out: _StrPath,
    joints: _Joints = None,
    joint_map: _JointMap = None,
    recursive: bool = False,
    threads: int = 0,
) -> dict[str, Any]: ...
def add_to_index(
    index: _StrPath,
    paths: Union[_StrPath, Sequence[_StrPath]],
    out: Optional[_StrPath] = None,
    recursive: bool = False,
    threads: int = 0,
) -> dict[str, Any]: ...
def index_info(index: _StrPath, verify: bool = False) -> dict[str, Any]: ...
def search(
    query: Union[_StrPath, Motion],
    index: _StrPath,
    k: int = 10,
    by: Literal["angular", "position"] = "angular",
    band: Optional[float] = None,
    rerank: Optional[str] = None,
    shortlist: Optional[int] = None,
    subsequence: bool = False,
    exclude_self: Optional[bool] = None,
    threads: int = 0,
) -> dict[str, Any]: ...

def evaluate_index(
    index: _StrPath,
    labels: _StrPath,
    label_column: str = "movement",
    ignore_unlabelled: bool = False,
    k: int = 10,
    shortlist: Optional[int] = None,
    queries: Optional[int] = None,
    seed: int = 1,
    band: Optional[float] = None,
    bootstrap: int = 1000,
    threads: int = 0,
) -> Retrieval: ...

class Retrieval:
    rankings: list[str]
    queries: list[str]
    seconds: float
    warnings: list[str]
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self, indent: int = 2) -> str: ...
    def to_text(self) -> str: ...
    def to_frame(self) -> Any: ...
    def write_report(self, dir: _StrPath) -> None: ...

class SearchHit:
    rank: int
    clip: str
    path: str
    distance: float
    score: Optional[float]
    start_frame: int
    end_frame: int
    start_s: float
    end_s: float
    index_clip: int
    def to_dict(self) -> dict[str, Any]: ...

class SearchResults(Sequence[SearchHit]):
    query: str
    excluded: Optional[str]
    stats: dict[str, Any]
    def __len__(self) -> int: ...
    def __getitem__(self, index: int) -> SearchHit: ...  # type: ignore[override]
    def to_dict(self) -> dict[str, Any]: ...
    def to_json(self) -> str: ...
    def to_text(self) -> str: ...
    def to_frame(self) -> Any: ...

class IndexClip:
    name: str
    path: str
    frames: int
    fps: float

class Index:
    closed: bool
    path: str
    clips: list[IndexClip]
    def __init__(self, path: _StrPath) -> None: ...
    def close(self) -> None: ...
    def __enter__(self) -> Index: ...
    def __exit__(self, *args: Any) -> None: ...
    def __len__(self) -> int: ...
    def search(
        self,
        query: Union[_StrPath, Motion],
        k: int = 10,
        by: Literal["angular", "position"] = "angular",
        band: Optional[float] = None,
        rerank: Optional[str] = None,
        shortlist: Optional[int] = None,
        subsequence: bool = False,
        exclude_self: bool = True,
        threads: int = 0,
    ) -> SearchResults: ...
