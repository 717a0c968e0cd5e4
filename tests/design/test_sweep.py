"""Sweeps: identical tables serially, in local processes and on a local Dask cluster;
interrupted sweeps resume; bad input leaves nothing behind."""

from __future__ import annotations

import dask
import numpy as np
import pyarrow.parquet as pq
import pytest
from dask import distributed

from wheelvib.cli import main
from wheelvib.design.sweep import make_definition, parse_axis, run_sweep, sample_points
from wheelvib.errors import ParameterError
from wheelvib.model import default_model, read_model

OUTPUTS = ["seat_peak_transmissibility", "pelvis_peak_frequency_hz", "static_deflection_m"]


@pytest.fixture(scope="module")
def definition():
    axes = [
        parse_axis("k7.stiffness_n_per_m=1e4:1e5:3"),
        parse_axis("k7.damping_n_s_per_m=100:1000:3"),
    ]
    return make_definition(default_model(), axes, OUTPUTS, chunk_size=2)


@pytest.fixture(scope="module")
def serial(definition, tmp_path_factory):
    return run_sweep(definition, tmp_path_factory.mktemp("serial"), workers=1)


def _same(a, b):
    assert list(a) == list(b)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])  # bit-identical: same code, same rows


def test_serial_table(serial, definition):
    t = serial.table
    assert serial.complete and serial.chunks_total == 5
    assert t["index"].tolist() == list(range(9))
    np.testing.assert_array_equal(
        np.column_stack([t["k7.stiffness_n_per_m"], t["k7.damping_n_s_per_m"]]),
        sample_points(definition),
    )
    # cross-check one row against a direct evaluation
    m = default_model().with_parameters({"k7.stiffness_n_per_m": 1e5, "k7.damping_n_s_per_m": 100})
    assert t["static_deflection_m"][6] == pytest.approx(81.33 * 9.80665 / 1e5, rel=1e-12)
    from wheelvib.analysis.harmonic import frequency_grid, harmonic_response

    peaks = harmonic_response(m, frequency_grid(0.5, 30, 0.05)).peaks("paper")
    assert t["seat_peak_transmissibility"][6] == peaks["seat"][1]
    # parquet holds the same table
    _same(
        {
            k: np.asarray(v)
            for k, v in pq.read_table(serial.directory / "results.parquet").to_pydict().items()
        },
        t,
    )


def test_local_processes_same_table(serial, definition, tmp_path):
    _same(run_sweep(definition, tmp_path, workers=2).table, serial.table)


def test_dask_local_cluster_same_table(serial, definition, tmp_path, tmp_path_factory):
    scratch = tmp_path_factory.mktemp("dask")  # not tempdir/dask-scratch-space (issue 21)
    with (
        dask.config.set({"temporary-directory": str(scratch)}),
        distributed.LocalCluster(
            n_workers=2,
            processes=False,
            threads_per_worker=1,
            dashboard_address=None,
            local_directory=str(scratch),
        ) as cluster,
    ):
        res = run_sweep(definition, tmp_path, scheduler=cluster.scheduler_address)
    _same(res.table, serial.table)


def test_interrupted_sweep_resumes(serial, definition, tmp_path):
    part = run_sweep(definition, tmp_path, workers=1, max_chunks=2)
    assert not part.complete and part.chunks_done == 2
    assert not (tmp_path / "results.csv").exists()
    chunk0 = (tmp_path / "chunks" / "chunk_00000.csv").read_bytes()
    rest = run_sweep(definition, tmp_path, workers=2)
    assert rest.complete and rest.chunks_computed == 3  # the 2 done chunks were skipped
    assert (tmp_path / "chunks" / "chunk_00000.csv").read_bytes() == chunk0
    _same(rest.table, serial.table)


def test_different_definition_in_same_folder_is_an_error(serial):
    other = make_definition(
        default_model(), [parse_axis("k7.stiffness_n_per_m=1e4:1e5:2")], OUTPUTS
    )
    with pytest.raises(ParameterError, match="already holds a different sweep"):
        run_sweep(other, serial.directory, workers=1)


def test_unreachable_scheduler(definition, tmp_path):
    out = tmp_path / "x"
    with pytest.raises(ParameterError, match="cannot reach Dask scheduler"):
        run_sweep(definition, out, scheduler="tcp://127.0.0.1:9", scheduler_timeout_s=1.0)
    assert not out.exists()


def test_bad_definitions():
    m = default_model()
    with pytest.raises(ParameterError, match="unknown parameter 'k77.stiffness_n_per_m'"):
        make_definition(m, [parse_axis("k77.stiffness_n_per_m=1:2:2")], OUTPUTS)
    with pytest.raises(ParameterError, match="lower bound 5 must be < upper bound 2"):
        parse_axis("k7.stiffness_n_per_m=5:2:3")
    with pytest.raises(ParameterError, match="unknown output"):
        make_definition(m, [parse_axis("k7.stiffness_n_per_m=1:2:2")], ["elbow_a_w"])
    with pytest.raises(ParameterError, match="needs a number of levels"):
        make_definition(m, [parse_axis("k7.stiffness_n_per_m=1:2")], OUTPUTS)


def test_cli_sweep_lhs_and_sensitivity(tmp_path, capsys):
    out = tmp_path / "s"
    args = [
        "sweep",
        "--model",
        "sdof",
        "--param",
        "suspension.stiffness_n_per_m=2000:8000",
        "--param",
        "mass.mass_kg=5:15",
        "--sampling",
        "saltelli",
        "--n",
        "16",
        "--output",
        "mass_peak_frequency_hz",
        "--workers",
        "1",
        "--out",
        str(out),
        "--json",
    ]
    assert main(args) == 0
    import json

    data = json.loads(capsys.readouterr().out)
    assert data["complete"] and data["rows"] == 16 * 4
    s = {d["parameter"]: d for d in data["sensitivity"]["mass_peak_frequency_hz"]["indices"]}
    assert set(s) == {"suspension.stiffness_n_per_m", "mass.mass_kg"}
    assert (out / "results.parquet").exists() and (out / "sensitivity.csv").exists()
    # bad input: clean one-line error, exit 2, nothing written
    bad = tmp_path / "bad"
    assert main(["sweep", "--param", "k7.stiffness_n_per_m=9:1:2", "--out", str(bad)]) == 2
    assert "lower bound" in capsys.readouterr().err
    assert not bad.exists()


def test_bounds_giving_an_invalid_model_are_rejected_up_front(tmp_path):
    with pytest.raises(
        ParameterError,
        match=r"lower bounds \(k7.stiffness_n_per_m=0\) give an invalid model.*stiff path",
    ):
        make_definition(default_model(), [parse_axis("k7.stiffness_n_per_m=0:1e4:2")], OUTPUTS)


def test_bounds_outside_the_domain_are_rejected(tmp_path):
    m = default_model()
    with pytest.raises(ParameterError, match="'k7.damping_n_s_per_m': lower bound -5 must be >= 0"):
        make_definition(m, [parse_axis("k7.damping_n_s_per_m=-5:10:2")], OUTPUTS)
    with pytest.raises(ParameterError, match="'head.mass_kg': lower bound 0 must be > 0"):
        make_definition(m, [parse_axis("head.mass_kg=0:10:2")], OUTPUTS)


def test_cushion_link_found_from_the_model():
    sd = ["static_deflection_m"]
    d = make_definition(read_model("seated4"), [parse_axis("head.mass_kg=4:6:2")], sd)
    assert d.cushion_link == "cushion"
    assert (
        make_definition(default_model(), [parse_axis("head.mass_kg=4:6:2")], sd).cushion_link
        == "k7"
    )
    sdof = read_model("sdof")
    axis = [parse_axis("mass.mass_kg=4:6:2")]
    with pytest.raises(ParameterError, match="--cushion-link"):
        make_definition(sdof, axis, sd)
    assert make_definition(sdof, axis, ["mass_peak_frequency_hz"]).cushion_link is None
    assert make_definition(sdof, axis, sd, cushion_link="suspension").cushion_link == "suspension"


def test_time_route_sweep_same_bytes_serially_in_workers_and_on_dask(tmp_path):
    """The worker path of issue 24 (workers started once, the model, the prepared ride and
    its road kept per worker): a batched time-route sweep gives the same chunk files, byte
    for byte, in this process, in local worker processes and on a Dask cluster."""
    from wheelvib.design.optimize import TimeRideSpec

    axes = [
        parse_axis("k7.stiffness_n_per_m=1.5e4:6e4:3"),
        parse_axis("k7.damping_n_s_per_m=200:900:2"),
    ]
    ride = TimeRideSpec("joints:width=0.02,spacing=0.3", 1.0, 1.0)
    d = make_definition(default_model(), axes, ["seat_a_w", "head_vdv"], ride=ride, chunk_size=2)

    def chunk_bytes(directory):
        return [p.read_bytes() for p in sorted((directory / "chunks").glob("chunk_*.csv"))]

    serial = run_sweep(d, tmp_path / "serial", workers=1)
    local = run_sweep(d, tmp_path / "local", workers=2)
    with distributed.LocalCluster(
        n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        dask = run_sweep(d, tmp_path / "dask", scheduler=cluster.scheduler_address)
    assert serial.chunks_total == 3
    ref = chunk_bytes(tmp_path / "serial")
    assert chunk_bytes(tmp_path / "local") == ref and chunk_bytes(tmp_path / "dask") == ref
    _same(local.table, serial.table)
    _same(dask.table, serial.table)


def test_parquet_from_buffers_is_what_pa_table_writes(tmp_path):
    """write_parquet hands numeric columns to Arrow as buffers (no pandas import): the file
    must be byte for byte what ``pa.table`` of the same columns writes, NaN included, and a
    column of another kind still goes through ``pa.array``."""
    import io

    import pyarrow as pa

    from wheelvib.design.sweep import write_parquet

    table = {
        "index": np.arange(5),
        "k7.stiffness_n_per_m": np.linspace(1e4, 1e5, 5),
        "seat_a_w": np.array([0.5, np.nan, 0.7, np.inf, 0.9]),
        "n": np.arange(5, dtype=np.uint32),
        "flag": np.array([True, False, True, True, False]),
    }
    meta = {"wheelvib_sweep_hash": "abc"}
    got = write_parquet(tmp_path / "r.parquet", table, meta).read_bytes()
    t = pa.table(table)
    t = t.replace_schema_metadata({**(t.schema.metadata or {}), **meta})
    buf = io.BytesIO()
    pq.write_table(t, buf)
    assert got == buf.getvalue()
    back = pq.read_table(tmp_path / "r.parquet")
    assert back.schema.metadata[b"wheelvib_sweep_hash"] == b"abc"
    np.testing.assert_array_equal(back.column("seat_a_w").to_numpy(), table["seat_a_w"])


def test_row_systems_are_each_rows_assembly_bit_for_bit():
    """The batched time-route sweep's matrices of all rows at once
    (:func:`wheelvib.design.sweep.row_systems`) are ``assemble(model.with_parameters(row))``
    of every row, bit for bit (masses, tied links, dampings); a field the assembly rule
    does not cover gives None (row-by-row assembly)."""
    from wheelvib.design.sweep import row_systems
    from wheelvib.fitting.parameters import expand_values
    from wheelvib.model.assembly import assemble

    model = default_model()
    names = ("k7.stiffness_n_per_m", "k10.stiffness_n_per_m+k11.stiffness_n_per_m",
             "k7.damping_n_s_per_m", "head.mass_kg")  # fmt: skip
    rng = np.random.default_rng(3)
    rows = np.column_stack([rng.uniform(1e4, 8e4, 5), rng.uniform(1e5, 3e5, 5),
                            rng.uniform(100, 1500, 5), rng.uniform(3, 6, 5)])  # fmt: skip
    systems = row_systems(model, names, rows)
    assert systems is not None and len(systems) == 5
    for row, s in zip(rows, systems, strict=True):
        values = dict(zip(names, map(float, row), strict=True))
        ref = assemble(model.with_parameters(expand_values(values)))
        for f in ("mass", "damping", "stiffness", "input_stiffness", "input_damping"):
            np.testing.assert_array_equal(getattr(s, f), getattr(ref, f))
    assert row_systems(model, ("front_left.wheel_radius_m",), rows[:, :1]) is None
