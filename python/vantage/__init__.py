"""vantage: next best views for finding objects with a depth camera in a known indoor map.

The bundle's arrays are read-only numpy views of the memory-mapped files (no copy); the search,
the bake and the depth camera are the library's own calls, so ``Search.next_view`` returns what
``vantage plan`` prints.

    >>> import vantage
    >>> b = vantage.Bundle("out/office_bundle")
    >>> s = vantage.Search(b)
    >>> s.next_view((1.0, 1.0, 0.0))["viewpoint"]["index"]
"""

import functools
import json

import numpy as np

from . import _vantage
from ._vantage import Error, Robot

__all__ = ["Bundle", "Search", "Robot", "Renderer", "Error", "bake", "render", "read_pcd"]


def _array(value, name, dtypes, shape):
    """`value` as a C-contiguous array of the first of `dtypes`, or ValueError saying what is wrong.

    shape: a tuple of ints and None (any length)."""
    a = np.asarray(value)
    if a.dtype.kind not in {np.dtype(d).kind for d in dtypes}:
        raise ValueError(
            f"{name}: dtype {a.dtype} is not accepted (expected {' or '.join(np.dtype(d).name for d in dtypes)})")
    if a.ndim != len(shape) or any(s is not None and s != n for s, n in zip(shape, a.shape)):
        want = "×".join("N" if s is None else str(s) for s in shape)
        raise ValueError(f"{name}: shape {a.shape} is not {want}")
    return np.ascontiguousarray(a, dtype=dtypes[0])


class Bundle(_vantage.Bundle):
    """A bake bundle (``vantage bake``): validated on load (format version, every file's hash,
    optionally the map it was baked from), its arrays memory-mapped.

    Zero-copy, read-only numpy views: ``viewpoints`` (V×3 or V×4 float32: x, y, yaw[, tilt]),
    ``targets`` (M×4 float32: x, y, z, container id), ``strength`` (O×H×W float32),
    ``strength_fused`` (H×W), and V's and Vᵀ's packed rows as the bundle stores them:
    ``v_offsets``, ``v_rows``, ``vt_offsets``, ``vt_rows``. ``visibility`` and ``visibility_t``
    decode them into scipy.sparse matrices.
    """

    def __init__(self, path, verify_hashes=True, expected_map=None):
        super().__init__(str(path), verify_hashes, "" if expected_map is None else str(expected_map))

    @property
    def manifest(self):
        """manifest.json as a dict."""
        return json.loads(self._manifest_json())

    @functools.cached_property
    def visibility(self):
        """V (viewpoints × container cells) as a scipy.sparse.csr_matrix, decoded once from the
        bundle's packed rows (a copy: 4 bytes an entry, where the bundle takes about 1; scipy keeps
        one index dtype, so the row pointers are converted to int32 when they fit)."""
        return _csr(*self._unpack(False), (self.n_viewpoints, self.n_cells))

    @functools.cached_property
    def visibility_t(self):
        """Vᵀ (container cells × viewpoints), as ``visibility``."""
        return _csr(*self._unpack(True), (self.n_cells, self.n_viewpoints))


def _csr(indptr, indices, shape):
    import scipy.sparse

    data = np.ones(indices.shape[0], dtype=np.bool_)
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape, copy=False)


class Search(_vantage.Search):
    """One object search over a bundle (the library's SearchSession, as ``vantage plan``,
    ``vantage sim`` and the ROS node run it): the explored mask, NewA per viewpoint, the views
    taken, the blacklist, the camera's tilt, the policies.

    robot: a ``vantage.Robot`` (``Robot.profile(name)`` for a robot profile) or a dict with
    v_lin_mps, omega_radps, t_dwell_s, tilt_radps (default: the command line's). policy:
    viewpoint_time (the paper's), viewpoint_only, frontier, frontier_clusters, expected_time
    (the least expected time to find under the prior). give_up_after: views of a cell V
    promised but the sensor never showed before it is given up (1 to 255). prior: one weight
    per container cell (finite, >= 0; normalised), or None for the bundle's own prior.
    """

    def __init__(self, bundle, robot=None, policy="viewpoint_time", give_up_after=3, prior=None):
        if not isinstance(bundle, _vantage.Bundle):
            raise TypeError(f"bundle: expected a vantage.Bundle, got {type(bundle).__name__}")
        r = Robot()
        if isinstance(robot, Robot):
            r = robot
        elif robot is not None:
            for key, value in dict(robot).items():
                if not hasattr(r, key):
                    raise ValueError(f"robot: unknown field '{key}' (v_lin_mps, omega_radps, t_dwell_s, tilt_radps)")
                setattr(r, key, float(value))
        if prior is not None:
            prior = [float(w) for w in prior]
        super().__init__(bundle, r, policy, int(give_up_after), prior)
        self.bundle = bundle

    def next_view(self, pose, policy=None, blacklist=(), region=None):
        """The next best view from pose (x, y, yaw): what ``vantage plan`` prints, as a dict —
        viewpoint {index, x_m, y_m, yaw_rad}, score, new_area_m2, time_s, path_length_m, path_m;
        viewpoint None and a reason when nothing reachable adds area. Views taken (``take``) and
        blacklisted viewpoints are never chosen; ``blacklist`` adds to that list for the rest of
        the search, ``region`` (≥ 3 corners (x, y); [] for everywhere) bounds it from now on."""
        pose = tuple(float(v) for v in pose)
        if len(pose) != 3:
            raise ValueError(f"pose: expected (x, y, yaw), got {len(pose)} values")
        if region is not None:
            region = [(float(x), float(y)) for x, y in region]
        return json.loads(self._next_view(pose, policy, [int(i) for i in blacklist], region))

    def take(self, viewpoint, cells=None):
        """Records the view taken at ``viewpoint``: the container cells it showed (``cells``;
        None: the ideal sensor, the bake's row of V) become explored, the view is not chosen
        again, the camera keeps its tilt, and cells V promised from there but not shown count a
        miss. Returns {viewpoint, new_cells, given_up}."""
        if cells is not None:
            cells = [int(c) for c in np.asarray(cells).ravel()]
        return self._take(int(viewpoint), cells)

    def observe(self, points, T_map_camera, apply=True):
        """Marks the container cells a point cloud shows explored (paper §4.3).

        points: N×3 (or H×W×3, organized) float32/float64 in the camera frame, NaN for no
        return; T_map_camera: 4×4 pose of that frame in the map. Returns what the frame showed
        (seen_cells, new_cells, new_area_m2, why points were not used)."""
        p = np.asarray(points)
        if p.ndim == 3:
            p = p.reshape(-1, p.shape[-1]) if p.shape[-1] == 3 else p
        p = _array(p, "points", (np.float32, np.float64), (None, 3))
        T = _array(T_map_camera, "T_map_camera", (np.float64, np.float32), (4, 4))
        if not np.all(np.isfinite(T)) or not np.allclose(T[3], [0, 0, 0, 1]):
            raise ValueError("T_map_camera: expected a finite rigid transform (last row 0 0 0 1)")
        return self._observe(p, T, bool(apply))

    @property
    def explored(self):
        """The explored mask: one uint8 per container cell (a copy)."""
        return self._explored

    @explored.setter
    def explored(self, mask):
        m = _array(mask, "explored", (np.uint8, np.bool_), (self.bundle.n_cells,))
        self._set_explored(m.astype(np.uint8, copy=False))


class Renderer(_vantage.Renderer):
    """The depth camera over a world (scene YAML or Gazebo SDF): Kinect frames with the bake's
    camera (from ``bundle``) or the default mount, with published noise models."""

    def __init__(self, world, bundle=None, model_path=()):
        super().__init__(str(world), bundle, [str(p) for p in model_path])


def render(world, pose, bundle=None, model_path=(), **options):
    """One depth frame of ``world`` with the robot at pose (x, y, yaw): a dict with ``points``
    (H×W×3 float32, NaN for no return), ``T_map_camera`` and pixel counts. Options: noise
    (none, nguyen2012, khoshelham2012), seed, tilt_deg, frame ('camera' or 'map'),
    max_incidence_deg."""
    return Renderer(world, bundle, model_path).render(tuple(float(v) for v in pose), **options)


def bake(map, semantics, out, **options):
    """Bakes an OctoMap (.bt/.ot) with its semantics into a bundle folder, as ``vantage bake``.
    Options: robot (a profile of maps/robots, or a file: camera, mount, tilts, radius), config,
    backend (embree, embree-pixel, cpu-dda, cuda, reference), yaws, viewpoint_stride, pixel_step,
    unknown_free, force. Returns a summary dict (with the coverage ceiling)."""
    return _vantage._bake(str(map), str(semantics), str(out), **options)


def read_pcd(path):
    """A PCD file as a dict: ``points`` (H×W×3 organized or N×3 float32) and ``sensor_pose``."""
    return _vantage.read_pcd(str(path))
