"""Parameter sweeps over any parameters of a model, in chunks that survive interruption.

A sweep is defined by a model, axes (parameter name and bounds, and for a grid the number of
levels), a sampling plan and the outputs to compute (names: :mod:`wheelvib.design.optimize`).

Sampling plans (all deterministic for a given seed):

* ``grid``: the Cartesian product of the axes' levels (linear, or geometric with ``log``);
* ``lhs``: Latin hypercube (``scipy.stats.qmc.LatinHypercube``), ``n`` points;
* ``sobol``: scrambled Sobol' sequence (``scipy.stats.qmc.Sobol``), ``n`` points;
* ``saltelli``: the A, B, AB_i matrices of Saltelli's scheme for Sobol' indices, n (d + 2)
  points (see :mod:`wheelvib.design.sensitivity`).

Execution and restart. The sample rows are cut into chunks of ``chunk_size``; each finished
chunk is written atomically to ``DIR/chunks/chunk_NNNNN.csv`` (floats as ``repr``, which reads
back bit-exactly). ``DIR/manifest.json`` holds the definition and its SHA-256 hash; a restart
with the same definition skips the chunks already on disk, and a different definition in the
same folder is an error. When all chunks exist, ``results.csv`` and ``results.parquet`` are
written (atomically). Chunks are evaluated serially (``workers=1``), in local processes
(``concurrent.futures.ProcessPoolExecutor``, the default) or on a Dask cluster
(``dask.distributed.Client(scheduler)``); the same rows give the same numbers on all three.
Local workers start once: forked from a fork server that has imported the package, each
serves many chunks and keeps what the chunks share (the model read from its TOML, the
prepared ride and its road's inputs on the time route), so a chunk costs its own rows only.
Without ``workers``, a sweep of less than about a second of work
(:data:`SMALL_SWEEP_WORK`) runs in this process, and so does a time-route sweep whose rows
are stepped together (:func:`_batchable`): its batch kernel already uses every core.
"""

from __future__ import annotations

import concurrent.futures
import functools
import hashlib
import io
import itertools
import json
import math
import os
import time
import tomllib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import qmc

from wheelvib._compat import has_module, require_extra
from wheelvib._version import __version__
from wheelvib.analysis.batch_time import batch_ride_metrics
from wheelvib.analysis.contact import uses_contact
from wheelvib.analysis.fast import NUMBA_AVAILABLE
from wheelvib.analysis.harmonic import frequency_grid
from wheelvib.analysis.timestep import ride_time_step
from wheelvib.design.occupant import find_cushion_link
from wheelvib.design.optimize import (
    OutputContext,
    RideSpec,
    TimeRideSpec,
    check_outputs,
    evaluate_outputs,
)
from wheelvib.design.sensitivity import saltelli_unit_sample
from wheelvib.errors import InputDataError, ParameterError
from wheelvib.excitation.road_spec import parse_road, ride_duration_s
from wheelvib.fitting.parameters import ParameterSpec, check_parameters, expand_values, make_spec
from wheelvib.io import (
    read_numeric_csv,
    read_numeric_table,
    read_text_bounded,
    sidecar_path,
    table_to_csv,
    write_bytes_atomic,
    write_csv,
    write_json,
)
from wheelvib.limits import (
    DEFAULT_LIMITS,
    Limits,
    frequency_cost,
    require_at_most,
    require_cost,
    require_number,
)
from wheelvib.model.assembly import SystemMatrices, assemble, mass_diagonal, structural_pattern
from wheelvib.model.io import model_from_dict, model_to_toml
from wheelvib.model.topology import Model
from wheelvib.processes import watched_process_pool

SAMPLINGS = ("grid", "lhs", "sobol", "saltelli")
SCHEDULER_TIMEOUT_S = 5.0


@dataclass(frozen=True)
class SweepAxis:
    """One swept parameter: bounds and (grid only) number of levels."""

    spec: ParameterSpec
    levels: int | None = None

    @property
    def name(self) -> str:
        return self.spec.name

    def to_dict(self) -> dict[str, Any]:
        return {**self.spec.to_dict(), "levels": self.levels}


def parse_axis(text: str, log: bool = False) -> SweepAxis:
    """Parse ``NAME=LOWER:UPPER[:LEVELS]`` (LEVELS needed for a grid)."""
    if "=" not in text:
        raise ParameterError(f"sweep parameter {text!r} must look like NAME=LOWER:UPPER[:N]")
    name, rng = text.split("=", 1)
    parts = rng.split(":")
    if len(parts) not in (2, 3):
        raise ParameterError(f"sweep parameter {text!r}: use LOWER:UPPER or LOWER:UPPER:N")
    try:
        lo, hi = float(parts[0]), float(parts[1])
        levels = int(parts[2]) if len(parts) == 3 else None
    except ValueError:
        raise ParameterError(f"sweep parameter {text!r}: bad number in {rng!r}") from None
    if levels is not None and levels < 2:
        raise ParameterError(f"sweep parameter {text!r}: need at least 2 levels, got {levels}")
    return SweepAxis(make_spec(name.strip(), lo, hi, log), levels)


@dataclass(frozen=True)
class SweepDefinition:
    """Everything that determines a sweep's table (its hash names it).

    Attributes
    ----------
    model_toml : str
        The model, as TOML text (so workers rebuild it exactly).
    axes : tuple of SweepAxis
    outputs : tuple of str
    sampling : {"grid", "lhs", "sobol", "saltelli"}
    n : int
        Points for lhs/sobol, base sample size N for saltelli (ignored for grid).
    seed : int
    chunk_size : int
    ride : RideSpec, TimeRideSpec or None
        The spectral ISO 8608 ride, or any road on the time route.
    harmonic_f_min_hz, harmonic_f_max_hz, harmonic_df_hz : float
    weighting : str
    cushion_link : str or None
        Link for ``static_deflection_m`` / ``cushion_relative_*`` (resolved by
        :func:`make_definition`; None when the model has none and no output needs it).
    """

    model_toml: str
    axes: tuple[SweepAxis, ...]
    outputs: tuple[str, ...]
    sampling: str = "grid"
    n: int = 64
    seed: int = 0
    chunk_size: int = 16
    ride: RideSpec | TimeRideSpec | None = field(default_factory=RideSpec)
    harmonic_f_min_hz: float = 0.5
    harmonic_f_max_hz: float = 30.0
    harmonic_df_hz: float = 0.05
    weighting: str = "Wk"
    cushion_link: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {
            "model_toml": self.model_toml,
            "axes": [a.to_dict() for a in self.axes],
            "outputs": list(self.outputs),
            "sampling": self.sampling,
            "n": self.n,
            "seed": self.seed,
            "chunk_size": self.chunk_size,
            "ride": None if self.ride is None else self.ride.to_dict(),
            "harmonic": [self.harmonic_f_min_hz, self.harmonic_f_max_hz, self.harmonic_df_hz],
            "weighting": self.weighting,
            "cushion_link": self.cushion_link,
        }

    def hash(self) -> str:
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(a.name for a in self.axes)

    def context(self) -> OutputContext:
        f = frequency_grid(self.harmonic_f_min_hz, self.harmonic_f_max_hz, self.harmonic_df_hz)
        return OutputContext(
            ride=self.ride,
            harmonic_frequency_hz=tuple(float(x) for x in f),
            weighting=self.weighting,
            cushion_link=self.cushion_link,
        )


def make_definition(
    model: Model,
    axes: Sequence[SweepAxis],
    outputs: Sequence[str],
    sampling: str = "grid",
    n: int = 64,
    seed: int = 0,
    chunk_size: int = 16,
    ride: RideSpec | TimeRideSpec | None = None,
    cushion_link: str | None = None,
    **kwargs: Any,
) -> SweepDefinition:
    """Validated :class:`SweepDefinition` (unknown parameters/outputs -> ParameterError).

    ``cushion_link`` defaults to :func:`wheelvib.design.occupant.find_cushion_link`; it is an
    error only if an output needs it and the model has no such link.
    """
    if not axes:
        raise ParameterError("a sweep needs at least one --param NAME=LOWER:UPPER[:N]")
    if sampling not in SAMPLINGS:
        raise ParameterError(f"unknown sampling {sampling!r}; use one of {', '.join(SAMPLINGS)}")
    check_parameters(model, [a.spec for a in axes])
    check_outputs(model, outputs)
    if sampling == "grid":
        missing = [a.name for a in axes if a.levels is None]
        if missing:
            raise ParameterError(
                f"grid sampling needs a number of levels for {missing[0]!r} (NAME=LO:HI:N)"
            )
    elif n < 2:
        raise ParameterError(f"--n must be >= 2 for {sampling} sampling, got {n}")
    if chunk_size < 1:
        raise ParameterError(f"chunk size must be >= 1, got {chunk_size}")
    needs_ride = any(
        o.endswith(("_a_w", "_rms_acceleration", "_vdv", "_mtvv"))
        or o.startswith("cushion_relative")
        for o in outputs
    )
    needs_link = any(
        o in ("static_deflection_m", "cushion_relative_displacement_3sigma_m") for o in outputs
    )
    if needs_link or cushion_link is not None:
        link = find_cushion_link(model, cushion_link)
    else:
        try:
            link = find_cushion_link(model)
        except ParameterError:
            link = None
    return SweepDefinition(
        model_toml=model_to_toml(model),
        cushion_link=link,
        axes=tuple(axes),
        outputs=tuple(outputs),
        sampling=sampling,
        n=int(n),
        seed=int(seed),
        chunk_size=int(chunk_size),
        ride=(ride or RideSpec()) if needs_ride else None,
        **kwargs,
    )


def _scale(axes: Sequence[SweepAxis], u: np.ndarray) -> np.ndarray:
    """Map unit-cube points to parameter values (log axes geometrically)."""
    out = np.empty_like(u)
    for j, a in enumerate(axes):
        lo, hi = a.spec.lower, a.spec.upper
        if a.spec.log:
            out[:, j] = np.exp(np.log(lo) + u[:, j] * (np.log(hi) - np.log(lo)))
        else:
            out[:, j] = lo + u[:, j] * (hi - lo)
    return out


def _unit_sobol(d: int, n: int, seed: int) -> np.ndarray:
    eng = qmc.Sobol(d, scramble=True, seed=seed)
    m = int(math.ceil(math.log2(n)))
    return eng.random_base2(m)[:n]


def n_rows(definition: SweepDefinition) -> int:
    """Rows of :func:`sample_points`, counted without sampling (exact integers)."""
    if definition.sampling == "grid":
        return math.prod(int(a.levels) for a in definition.axes)
    if definition.sampling == "saltelli":
        return definition.n * (len(definition.axes) + 2)
    return definition.n


def sample_points(definition: SweepDefinition) -> np.ndarray:
    """The sweep's sample matrix, shape (n_rows, n_axes)."""
    axes = definition.axes
    d = len(axes)
    if definition.sampling == "grid":
        levels = []
        for a in axes:
            u = np.linspace(0.0, 1.0, a.levels)
            levels.append(_scale([a], u[:, None])[:, 0])
        return np.array(list(itertools.product(*levels)), float)
    if definition.sampling == "lhs":
        u = qmc.LatinHypercube(d, seed=definition.seed).random(definition.n)
        return _scale(axes, u)
    if definition.sampling == "sobol":
        return _scale(axes, _unit_sobol(d, definition.n, definition.seed))
    return _scale(axes, saltelli_unit_sample(d, definition.n, definition.seed))


#: Fields whose change leaves the wheel inputs of a ride unchanged (masses, links), so that
#: the rows of a time-route sweep can share one road in one batch kernel call.
_BATCHABLE_FIELDS = ("mass_kg", "stiffness_n_per_m", "damping_n_s_per_m")


def _batchable(model: Model, names: Sequence[str], ctx: OutputContext) -> bool:
    """Rows can be stepped together (:func:`wheelvib.analysis.batch_time.batch_ride_metrics`):
    the time route, a linear model (no unilateral contact, no cushion stop), a road that is
    not a line spectrum (whose start is the exact steady state), and swept parameters that
    do not change the road's inputs (no wheel radius, geometry, unevenness, amplitude)."""
    if not ctx.time_route or uses_contact(model, ctx.ride.contact):
        return False
    if parse_road(ctx.ride.road).is_line_spectrum:
        return False
    return all(t.rsplit(".", 1)[-1] in _BATCHABLE_FIELDS for n in names for t in n.split("+"))


def row_systems(
    model: Model, names: Sequence[str], rows: np.ndarray
) -> list[SystemMatrices] | None:
    """``[assemble(model.with_parameters(row)) for row in rows]`` bit for bit, for rows
    that set masses, link stiffnesses and dampings of a 1-D model (:func:`_batchable`),
    without a Model per row: the seed paper's assembly rule
    (:func:`wheelvib.model.assembly.assemble`, eqs. 34-60) run once over all rows, each
    link's contribution added in the model's link order, so every entry is the same sum
    of the same numbers in the same order as one row's own assembly. None where that does
    not apply (a planar model, another field, a name the model does not have) or where the
    first row does not reproduce :func:`~wheelvib.model.assembly.assemble` exactly: the
    caller then assembles row by row."""
    if model.is_planar or rows.ndim != 2 or rows.shape[0] == 0:
        return None
    bodies, inputs = model.body_names, model.input_names
    bi = {b: i for i, b in enumerate(bodies)}
    ii = {p: i for i, p in enumerate(inputs)}
    links = {ln.name: ln for ln in model.links}
    mass_of = {b.name: b for b in model.bodies}
    values: dict[tuple[str, str], np.ndarray] = {}
    for j, name in enumerate(names):
        for t in name.split("+"):
            record, _, fld = t.rpartition(".")
            known = record in mass_of if fld == "mass_kg" else record in links
            if (
                fld not in _BATCHABLE_FIELDS
                or not known
                or (record in mass_of) == (record in links)
            ):
                return None
            values[(record, fld)] = np.array([float(v) for v in rows[:, j]])
    B, n, m = rows.shape[0], len(bodies), len(inputs)
    diag = mass_diagonal(model)
    M = np.zeros((B, n, n))
    for i in range(n):
        M[:, i, i] = diag[i]
    for b in model.bodies:  # a 1-D model: one DOF per body, in order
        if (b.name, "mass_kg") in values:
            M[:, bi[b.name], bi[b.name]] = values[(b.name, "mass_kg")]
    K, C = np.zeros((B, n, n)), np.zeros((B, n, n))
    K0, C0 = np.zeros((B, n, m)), np.zeros((B, n, m))
    for ln in model.links:  # wheelvib.model.assembly._assemble_1d over the rows
        k = values.get((ln.name, "stiffness_n_per_m"), ln.stiffness_n_per_m)
        c = values.get((ln.name, "damping_n_s_per_m"), ln.damping_n_s_per_m)
        a, b = ln.a, ln.b
        if a in ii:
            a, b = b, a
        i = bi[a]
        K[:, i, i] += k
        C[:, i, i] += c
        if b in bi:
            j = bi[b]
            K[:, j, j] += k
            C[:, j, j] += c
            K[:, i, j] -= k
            K[:, j, i] -= k
            C[:, i, j] -= c
            C[:, j, i] -= c
        else:
            p = ii[b]
            K0[:, i, p] += k
            C0[:, i, p] += c
    try:
        np.linalg.cholesky(K)  # assemble's check, every row at once
    except np.linalg.LinAlgError:
        return None  # assembled row by row, whose error names the problem
    out = [SystemMatrices(M[r], C[r], K[r], K0[r], C0[r], bodies, inputs) for r in range(B)]
    first = assemble(model.with_parameters(expand_values(dict(zip(names, map(float, rows[0]),
                                                                  strict=True)))))  # fmt: skip
    same = all(
        np.array_equal(getattr(first, f), getattr(out[0], f))
        for f in ("mass", "damping", "stiffness", "input_stiffness", "input_damping")
    )
    return out if same and first.body_names == bodies else None


def _time_step_groups(ctx, systems: Sequence[SystemMatrices]) -> list[np.ndarray]:
    """The rows' indices grouped by the time step of their own ride (in order of the step).

    Over a road with vertical edges and no given step, a ride's step follows its model's
    highest natural frequency (:func:`wheelvib.analysis.timestep.ride_time_step`), so rows
    that sweep masses or stiffnesses may ride at different steps; each group is stepped in
    one kernel call over its own road inputs (before, every row rode the first row's step:
    a row's numbers then depended on which row came first in its call; found by the
    review)."""
    spec = parse_road(ctx.ride.road)
    everyone = [np.arange(len(systems))]
    if ctx.ride.dt_s is not None or not spec.is_event:
        return everyone
    steps = np.array(
        [ride_time_step(None, spec, ctx.ride.speed_m_s, None, system=s).dt_s for s in systems]
    )
    return [np.flatnonzero(steps == d) for d in np.unique(steps)]


def _batch_time_outputs(
    models: Sequence[Model],
    outputs: Sequence[str],
    ctx,
    systems: Sequence[SystemMatrices] | None = None,
) -> np.ndarray:
    """The ride outputs of ``models`` from one batch kernel call over the shared road (each
    row equals ``ctx.ride.ride(model)``: same time step, start, road; tested to 1e-6); the
    other outputs one model at a time. ``systems``: the rows' assembled matrices, if held
    (:func:`row_systems`; then ``models`` need only hold the first row's model, unless
    outputs other than the ride's are asked for)."""
    # the prepared ride of the first row: its road's chunks are built once per worker and
    # shared by every chunk of rows it evaluates (TimeRideSpec.plan, RidePlan.road_chunks)
    chunks = ctx.ride.plan(models[0]).road_chunks()
    field = {"a_w": "a_w_m_s2", "vdv": "vdv_m_s1_75", "mtvv": "mtvv_m_s2",
             "rms_acceleration": "rms_acceleration_m_s2"}  # fmt: skip
    names = tuple(models[0].body_names)
    wanted: list[tuple[int, str, str]] = []
    rest = []
    for j, o in enumerate(outputs):
        body, _, suffix = (
            o.rpartition("_") if o.endswith(("_a_w", "_vdv", "_mtvv")) else ("", "", "")
        )
        if o.endswith("_rms_acceleration"):
            body, suffix = o[: -len("_rms_acceleration")], "rms_acceleration"
        elif o.endswith("_a_w"):
            body, suffix = o[:-4], "a_w"
        if suffix in field and body in names:
            wanted.append((j, body, suffix))
        else:
            rest.append(j)
    # only the bodies of the weighted outputs are weighted in the kernel
    # (and only the bodies of the unweighted ones gather their statistics)
    weighted = sorted({b for _, b, sfx in wanted if sfx != "rms_acceleration"})
    plain = sorted({b for _, b, sfx in wanted if sfx == "rms_acceleration"})
    batch = batch_ride_metrics(
        list(models) if systems is None else list(systems),
        chunks,
        weighting=ctx.weighting,
        x0="static",
        bodies=weighted,
        unweighted_bodies=plain,
        layout=ctx.batch_layout,
        structure=structural_pattern(models[0]),
    )
    res = np.empty((batch.a_w_m_s2.shape[0], len(outputs)))
    for j, body, suffix in wanted:
        res[:, j] = getattr(batch, field[suffix])[:, batch.body_names.index(body)]
    if rest:
        other = [outputs[j] for j in rest]
        for i, m in enumerate(models):
            out = evaluate_outputs(m, other, ctx)
            res[i, rest] = [out[o] for o in other]
    return res


def _ride_outputs_only(outputs: Sequence[str], model: Model) -> bool:
    """Every output is a ride metric of a body that the batch kernel computes
    (:func:`_batch_time_outputs`: ``<body>_a_w``, ``_vdv``, ``_mtvv``, ``_rms_acceleration``)."""
    names = set(model.body_names)
    for o in outputs:
        for suffix in ("_rms_acceleration", "_a_w", "_vdv", "_mtvv"):
            if o.endswith(suffix) and o[: -len(suffix)] in names:
                break
        else:
            return False
    return True


@functools.lru_cache(maxsize=4)
def _sweep_model(model_toml: str) -> Model:
    """The sweep's model, read once per worker process (a model is immutable)."""
    return model_from_dict(tomllib.loads(model_toml), source="<sweep model>")


#: Modules a sweep worker imports once, in the fork server (wheelvib.processes).
_WORKER_PRELOAD = ("wheelvib.design.sweep",)
#: A sweep whose remaining rows hold fewer time steps (or harmonic frequencies) than this
#: runs in this process when ``workers`` is not given: about a second of work, less than it
#: takes to start worker processes.
SMALL_SWEEP_WORK = 5_000_000


#: Fewest rows for which a sweep's batched rows use the sparse factor's layout
#: (``batch_ride_metrics(layout="auto")``, two blocks of 64 rows or more); smaller sweeps
#: the dense lanes. Chosen once per sweep, from its row count, so every chunk of it runs
#: the same layout whichever path computes it (in this process in groups of
#: BATCH_GROUP_ROWS, in workers or on Dask a chunk at a time): the same table.
SPARSE_SWEEP_ROWS = 128


def batch_layout(n_rows: int) -> str:
    """The batch kernel's layout for a sweep of ``n_rows`` rows (:data:`SPARSE_SWEEP_ROWS`;
    the dense lanes without numba, where the sparse blocks' lanes run as Python loops)."""
    return "auto" if n_rows >= SPARSE_SWEEP_ROWS and NUMBA_AVAILABLE else "lanes"


#: Rows of a batched time-route sweep stepped together in one kernel call when the sweep
#: runs in this process (several chunks; each chunk's file is written as it would be alone).
BATCH_GROUP_ROWS = 256


def _work_per_row(model: Model, ctx: OutputContext) -> float:
    """Time steps (time route) or frequencies of one row: the estimate of
    :data:`SMALL_SWEEP_WORK`."""
    nf = len(ctx.harmonic_frequency_hz)
    if not ctx.time_route:
        return float(nf)
    plan = ctx.ride.plan(model)
    T = ride_duration_s(model, plan.spec, plan.speed_m_s, plan.duration_s, plan.dt_s)
    return T / plan.dt_s + nf


def evaluate_chunk(
    model_toml: str, names: Sequence[str], rows: np.ndarray, outputs: Sequence[str], ctx
) -> np.ndarray:
    """Outputs for each row of ``rows`` (runs in a worker): shape (n_rows, n_outputs).

    On the time route the rows of a linear model are stepped together in one batch kernel
    call when the swept parameters leave the road unchanged (:func:`_batchable`)."""
    model = _sweep_model(model_toml)

    def row_model(row) -> Model:
        return model.with_parameters(expand_values(dict(zip(names, map(float, row), strict=True))))

    if rows.shape[0] and _batchable(model, names, ctx):
        # the rows' matrices at once (no Model per row) when the ride's outputs are all
        systems = row_systems(model, names, rows) if _ride_outputs_only(outputs, model) else None
        models = None if systems is not None else [row_model(r) for r in rows]
        held = systems if systems is not None else [assemble(m) for m in models]
        res = np.empty((rows.shape[0], len(outputs)))
        for idx in _time_step_groups(ctx, held):  # one kernel call per time step
            if systems is not None:
                part = _batch_time_outputs(
                    [row_model(rows[idx[0]])], outputs, ctx, [systems[i] for i in idx]
                )
            else:
                part = _batch_time_outputs([models[i] for i in idx], outputs, ctx)
            res[idx] = part
        return res
    models = [row_model(row) for row in rows]
    res = np.empty((rows.shape[0], len(outputs)))
    for i, m in enumerate(models):
        out = evaluate_outputs(m, outputs, ctx)
        res[i] = [out[o] for o in outputs]
    return res


@dataclass(frozen=True)
class SweepResult:
    """Outcome of :func:`run_sweep`.

    Attributes
    ----------
    complete : bool
        All chunks done (then ``table`` is filled and the result files written).
    chunks_done, chunks_total, chunks_computed : int
    table : dict of str to ndarray or None
        Columns ``index``, the parameters and the outputs, in row order.
    directory : Path
    hash : str
    chunks_rejected : tuple of str
        Chunk files found on disk that failed verification on resume (another sweep's,
        truncated, edited, swapped: :func:`verify_chunks`) and were computed again, each
        with the reason.
    """

    complete: bool
    chunks_done: int
    chunks_total: int
    chunks_computed: int
    table: dict[str, np.ndarray] | None
    directory: Path
    hash: str
    chunks_rejected: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        return {
            "complete": self.complete,
            "chunks_done": self.chunks_done,
            "chunks_total": self.chunks_total,
            "chunks_computed": self.chunks_computed,
            "chunks_rejected": list(self.chunks_rejected),
            "rows": 0 if self.table is None else int(self.table["index"].size),
            "directory": str(self.directory),
            "hash": self.hash,
            "files": (
                [str(self.directory / n) for n in ("results.csv", "results.parquet")]
                if self.complete and (self.directory / "results.parquet").exists()
                else [str(self.directory / "results.csv")]
                if self.complete
                else []
            ),
        }


def _chunk_path(directory: Path, i: int) -> Path:
    return directory / "chunks" / f"chunk_{i:05d}.csv"


def _has_results(directory: Path) -> bool:
    """Whether a sweep folder holds any computed chunk (or final table)."""
    chunks = directory / "chunks"
    if chunks.is_dir() and any(chunks.glob("chunk_*.csv")):
        return True
    return (directory / "results.csv").exists()


def _manifest(h: str, definition: SweepDefinition, checksums: dict[int, str]) -> dict[str, Any]:
    return {
        "hash": h,
        "definition": definition.to_dict(),
        "chunks": {str(i): checksums[i] for i in sorted(checksums)},
    }


def _chunk_text(
    X: np.ndarray, i: int, cs: int, names, outputs, values: np.ndarray
) -> tuple[str, dict[str, Any]]:
    rows = X[i * cs : (i + 1) * cs]
    cols: dict[str, Any] = {"index": np.arange(i * cs, i * cs + rows.shape[0])}
    for j, n in enumerate(names):
        cols[n] = rows[:, j]
    for j, o in enumerate(outputs):
        cols[o] = values[:, j]
    return table_to_csv(cols), cols


def verify_chunks(
    directory: Path,
    definition: SweepDefinition,
    X: np.ndarray,
    h: str,
    manifest_checksums: dict[str, str],
) -> tuple[dict[int, str], list[str]]:
    """Check every chunk file of a sweep folder before it is trusted on resume.

    A chunk is kept when its sidecar (``chunk_NNNNN.meta.json``) names this sweep's hash
    and the SHA-256 of the file, the file has that checksum (and the manifest's, when the
    manifest lists it), and it parses to the expected columns, row indices and parameter
    values (the sample points of this definition, compared exactly: the CSV holds them to
    17 significant digits). Anything else -- a truncated, edited or swapped chunk, another
    sweep's chunk left after its manifest was deleted, a chunk of a killed write without
    its sidecar -- is deleted, so that it is computed again, and reported.

    Returns ({chunk index: checksum} of the kept chunks, [reasons of the rejected]).
    """
    cs = definition.chunk_size
    n_chunks = max(1, math.ceil(X.shape[0] / cs))
    names, outputs = definition.names, definition.outputs
    expected_cols = ["index", *names, *outputs]
    kept: dict[int, str] = {}
    rejected: list[str] = []
    folder = directory / "chunks"
    if not folder.is_dir():
        return kept, rejected
    for p in sorted(folder.glob("chunk_*.csv")):
        try:
            i = int(p.stem.split("_", 1)[1])
        except ValueError:
            continue
        meta_path = sidecar_path(p)
        why = None
        try:
            data = p.read_bytes()
            sha = hashlib.sha256(data).hexdigest()
            meta = json.loads(read_text_bounded(meta_path, "sweep manifest"))
        except (OSError, ValueError):
            data, sha, meta = b"", "", {}
            why = "unreadable, or no sidecar with its checksum (killed while written?)"
        if why is None and i >= n_chunks:
            why = f"beyond this sweep's {n_chunks} chunks"
        if why is None and meta.get("sweep_hash") != h:
            why = "written by another sweep (hash differs)"
        if why is None and meta.get("sha256") != sha:
            why = "checksum differs from its sidecar (edited or truncated)"
        if why is None and manifest_checksums.get(str(i), sha) != sha:
            why = "checksum differs from the manifest (edited, truncated or swapped)"
        if why is None:
            try:
                t = read_numeric_table(io.BytesIO(data), name=str(p))
            except InputDataError as exc:
                t, why = None, f"unreadable ({exc})"
            if t is not None:
                rows = X[i * cs : (i + 1) * cs]
                idx = np.arange(i * cs, i * cs + rows.shape[0])
                if list(t.columns) != expected_cols:
                    why = f"columns {list(t.columns)} are not {expected_cols}"
                elif t.columns["index"].size != idx.size or np.any(t.columns["index"] != idx):
                    why = f"rows are not {idx[0]}-{idx[-1]} (truncated or swapped)"
                elif any(np.any(t.columns[n] != rows[:, j]) for j, n in enumerate(names)):
                    why = "parameter values are not this sweep's sample points (swapped?)"
        if why is None:
            kept[i] = sha
            continue
        rejected.append(f"{p.name}: {why}")
        for q in (p, meta_path):
            try:
                q.unlink()
            except OSError:
                pass
    return kept, rejected


def _prepare_directory(directory: Path, definition: SweepDefinition) -> str:
    """Write (or check) the folder's manifest. A manifest of a different sweep blocks the
    folder only once that sweep has computed something: a manifest left by a refused or
    killed-at-once request (no chunk on disk) is replaced."""
    h = definition.hash()
    manifest = directory / "manifest.json"
    if manifest.exists():
        try:
            old = json.loads(read_text_bounded(manifest, "sweep manifest"))
        except (OSError, InputDataError, json.JSONDecodeError) as exc:
            if _has_results(directory):
                raise ParameterError(f"{manifest}: unreadable sweep manifest ({exc})") from None
            old = {}
        if old.get("hash") != h and not _has_results(directory):
            write_json(manifest, {"hash": h, "definition": definition.to_dict()})
        elif old.get("hash") != h:
            raise ParameterError(
                f"{directory} already holds a different sweep (manifest hash "
                f"{str(old.get('hash'))[:12]}..., this one {h[:12]}...); use another --out "
                "folder or delete it"
            )
    else:
        write_json(manifest, {"hash": h, "definition": definition.to_dict()})
    return h


def _connect(scheduler: str, timeout_s: float):
    require_extra("sweep", "wheelvib sweep --scheduler")
    from dask.distributed import Client

    try:
        return Client(scheduler, timeout=f"{timeout_s}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ParameterError(
            f"cannot reach Dask scheduler {scheduler!r} within {timeout_s:g} s "
            f"({type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''})"
        ) from None


def run_sweep(
    definition: SweepDefinition,
    directory: str | os.PathLike[str],
    workers: int | None = None,
    scheduler: str | None = None,
    max_chunks: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    scheduler_timeout_s: float = SCHEDULER_TIMEOUT_S,
    limits: Limits | None = DEFAULT_LIMITS,
) -> SweepResult:
    """Run (or resume) a sweep into ``directory`` (module docstring).

    Parameters
    ----------
    definition : SweepDefinition
    directory : path-like
    workers : int, optional
        Local processes (default: ``os.cpu_count()``); 1 runs serially in this process.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``); overrides ``workers``.
    max_chunks : int, optional
        Compute at most this many new chunks, then stop (the sweep stays resumable).
    progress : callable(done, total), optional
    limits : Limits or None
        Work budget (:mod:`wheelvib.limits`): the number of rows is checked before anything
        is sampled or written.
    """
    d = Path(directory)
    if workers is not None:
        require_number(workers, "workers (--workers)", integer=True, ge=1)
    # the sample matrix and the chunk files: refused before the manifest is written
    rows = n_rows(definition)
    require_at_most(
        rows,
        None if limits is None else limits.max_sweep_rows,
        "sweep rows (product of the grid levels, or the sample size)",
        scope="" if limits is None else limits.scope,
        hint="use fewer levels (--param NAME=LO:HI:N) or a smaller --n",
    )
    model = model_from_dict(tomllib.loads(definition.model_toml), source="<sweep model>")
    nf = definition.context().harmonic_frequency_hz.__len__()
    nf += 0 if definition.ride is None else definition.ride.n_frequencies
    require_cost(
        frequency_cost(nf, len(model.bodies), len(model.inputs)).times(rows),
        limits,
        what=f"sweep of {rows:,} rows",
        hint="use fewer rows, a coarser --df or a smaller model",
    )
    client = _connect(scheduler, scheduler_timeout_s) if scheduler else None
    try:
        h = _prepare_directory(d, definition)
        X = sample_points(definition)
        cs = definition.chunk_size
        n_chunks = max(1, math.ceil(X.shape[0] / cs))
        checksums, rejected = verify_chunks(d, definition, X, h, _manifest_checksums(d))
        last_manifest = [time.monotonic()]

        def write_manifest() -> None:
            write_json(d / "manifest.json", _manifest(h, definition, checksums))
            last_manifest[0] = time.monotonic()

        write_manifest()
        todo = [i for i in range(n_chunks) if i not in checksums]
        done0 = n_chunks - len(todo)
        if max_chunks is not None:
            todo = todo[: max(0, int(max_chunks))]
        ctx = replace(definition.context(), batch_layout=batch_layout(X.shape[0]))
        args = (definition.model_toml, definition.names)
        names = definition.names
        outputs = definition.outputs
        computed = 0

        def save(i: int, values: np.ndarray) -> None:
            nonlocal computed
            text, cols = _chunk_text(X, i, cs, names, outputs, values)
            data = text.encode("utf-8")
            sha = hashlib.sha256(data).hexdigest()
            p = write_bytes_atomic(_chunk_path(d, i), data)
            # the sidecar after the chunk: a chunk without it is recomputed on resume
            write_json(
                sidecar_path(p),
                {
                    "file": p.name,
                    "columns": list(cols),
                    "rows": int(cols["index"].size),
                    "provenance": [f"wheelvib sweep chunk {i}, hash {h}"],
                    "wheelvib_version": __version__,
                    "sweep_hash": h,
                    "chunk": i,
                    "sha256": sha,
                },
            )
            checksums[i] = sha
            if time.monotonic() - last_manifest[0] > MANIFEST_INTERVAL_S:
                write_manifest()
            computed += 1
            if progress is not None:
                progress(done0 + computed, n_chunks)

        if progress is not None:
            progress(done0, n_chunks)
        if client is not None:
            from dask.distributed import as_completed

            futs = {}
            for i in todo:
                fut = client.submit(
                    evaluate_chunk, *args, X[i * cs : (i + 1) * cs], outputs, ctx, pure=False
                )
                futs[fut] = i
            for fut in as_completed(list(futs), loop=client.loop):
                save(futs[fut], fut.result())
        elif (
            (workers or os.cpu_count() or 1) <= 1
            or len(todo) <= 1
            or (
                workers is None
                and (
                    _batchable(model, names, ctx)
                    or len(todo) * cs * _work_per_row(model, ctx) < SMALL_SWEEP_WORK
                )
            )
        ):
            # in this process: a small sweep, or batched time-route rows, whose batch
            # kernel already runs on every core (numba prange over blocks of
            # configurations), so worker processes would only add their start-up. Batched
            # rows of several chunks share one kernel call (each row's numbers do not
            # depend on its neighbours: the files are those of one chunk a call)
            group = max(1, BATCH_GROUP_ROWS // cs) if _batchable(model, names, ctx) else 1
            for g in range(0, len(todo), group):
                ids = todo[g : g + group]
                rows = np.concatenate([X[i * cs : (i + 1) * cs] for i in ids])
                values = evaluate_chunk(*args, rows, outputs, ctx)
                at = 0
                for i in ids:
                    k = X[i * cs : (i + 1) * cs].shape[0]
                    save(i, values[at : at + k])
                    at += k
        else:
            # forkserver workers that die with this process, started once with the package
            # imported in the fork server; each serves many chunks (wheelvib.processes)
            with watched_process_pool(workers, preload=_WORKER_PRELOAD) as pool:
                futs = {
                    pool.submit(evaluate_chunk, *args, X[i * cs : (i + 1) * cs], outputs, ctx): i
                    for i in todo
                }
                for fut in concurrent.futures.as_completed(futs):
                    save(futs[fut], fut.result())
        write_manifest()
    finally:
        if client is not None:
            client.close()
    done = sum(i in checksums for i in range(n_chunks))
    if done < n_chunks:
        return SweepResult(False, done, n_chunks, computed, None, d, h, tuple(rejected))
    table = read_sweep_table(d, n_chunks)
    write_csv(d / "results.csv", table, provenance=f"wheelvib sweep, hash {h}")
    if has_module("pyarrow"):  # results.parquet needs pyarrow (the sweep extra)
        write_parquet(d / "results.parquet", table, {"wheelvib_sweep_hash": h})
    return SweepResult(True, done, n_chunks, computed, table, d, h, tuple(rejected))


#: Seconds between rewrites of the manifest's checksums while a sweep runs (each chunk's
#: own sidecar holds its checksum at once).
MANIFEST_INTERVAL_S = 2.0


def _manifest_checksums(directory: Path) -> dict[str, str]:
    try:
        old = json.loads(read_text_bounded(directory / "manifest.json", "sweep manifest"))
    except (OSError, ValueError):
        return {}
    chunks = old.get("chunks") if isinstance(old, dict) else None
    return {str(k): str(v) for k, v in chunks.items()} if isinstance(chunks, dict) else {}


def read_sweep_table(directory: Path, n_chunks: int) -> dict[str, np.ndarray]:
    """Concatenate the chunk files in row order."""
    parts = [read_numeric_csv(_chunk_path(directory, i)) for i in range(n_chunks)]
    table = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    table["index"] = table["index"].astype(int)
    return table


def write_parquet(path: Path, table: dict[str, np.ndarray], metadata: dict[str, str]) -> Path:
    """Write the columns as a Parquet file atomically (pyarrow).

    Numeric 1-D columns are handed to Arrow as their buffers (:func:`_arrow_column`), which
    writes the same bytes as ``pa.table`` but without the pandas import (0.25-0.3 s) that
    ``pa.array``'s check for pandas objects costs (issue 24)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    t = pa.Table.from_arrays([_arrow_column(pa, v) for v in table.values()], names=list(table))
    t = t.replace_schema_metadata({**(t.schema.metadata or {}), **metadata})
    buf = io.BytesIO()
    pq.write_table(t, buf)
    return write_bytes_atomic(path, buf.getvalue())


def _arrow_column(pa, values):
    """One column as an Arrow array: integers and floats zero-copy from their buffer (no
    null bitmap: NaN stays a NaN, as in ``pa.array``), anything else through ``pa.array``."""
    v = np.asarray(values)
    if v.ndim == 1 and v.dtype.kind in "iuf" and v.dtype.isnative:
        v = np.ascontiguousarray(v)
        return pa.Array.from_buffers(pa.from_numpy_dtype(v.dtype), len(v), [None, pa.py_buffer(v)])
    return pa.array(v)
