"""Dask execution gives exactly the serial results (LocalCluster on loopback only)."""

from __future__ import annotations

import builtins
import logging

import numpy as np
import pytest

from orthoglide_cas.base.exceptions import InputError
from orthoglide_cas.cli import main
from orthoglide_cas.maps import distributed as dist
from orthoglide_cas.maps.accuracy_map import box_grid, compute_map, plane_grid
from orthoglide_cas.maps.placement import place

distributed = pytest.importorskip("distributed", reason="dask.distributed not installed")

FIELDS = ("max_mm", "mean_mm", "peak_velocity", "peak_acceleration", "status")


def _same(a, b):
    for name in FIELDS:
        assert np.array_equal(getattr(a.result, name), getattr(b.result, name), equal_nan=True)


@pytest.fixture(scope="module")
def cluster():
    """Two worker processes on 127.0.0.1 (random ports, no dashboard)."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", protocol="tcp", scheduler_port=0,
                                  dashboard_address="127.0.0.1:0",
                                  silence_logs=logging.ERROR) as c:
        yield c


@pytest.fixture(scope="module")
def client(cluster):
    with distributed.Client(cluster) as c:
        yield c


def test_map_on_two_processes_is_identical(client):
    grid = plane_grid("z=-40", (-300, 300), 30)  # includes workspace and singular centres
    serial = compute_map(grid, samples=201, chunk=50)
    remote = compute_map(grid, samples=201, chunk=50, client=client)
    _same(serial, remote)
    assert remote.params["backend"] == "dask"
    assert len(set(serial.status.tolist())) >= 3


def test_map_on_threads_via_our_context_manager_is_identical():
    grid = box_grid((-100, 100, -100, 100, -100, 100), 50)
    serial = compute_map(grid, samples=101, chunk=16)
    with dist.dask_client(workers=2, processes=False) as c:
        assert c.scheduler.address.startswith("tcp://127.0.0.1:")
        remote = compute_map(grid, samples=101, chunk=16, client=c)
    _same(serial, remote)


def test_place_on_dask_is_identical(client):
    kw = dict(box=(-60, 60, -60, 60, 0, 40), samples=101, coarse=5, starts=2,
              check_samples=201, check_points=5, certify_width=None)
    a = place(**kw)
    b = place(client=client, **kw)
    assert a.center == b.center and a.worst_max_mm == b.worst_max_mm
    assert a.refinement == b.refinement and a.check == b.check


def test_cli_scheduler_address_gives_the_serial_files(tmp_path, cluster, capsys):
    args = ["map", "--range", "-100", "100", "--step", "25", "--samples", "101", "--no-plot"]
    assert main([*args, "--serial", "--out", str(tmp_path / "s")]) == 0
    assert main([*args, "--scheduler", cluster.scheduler_address,
                 "--out", str(tmp_path / "d")]) == 0
    assert "on dask" in capsys.readouterr().out
    s, d = np.load(tmp_path / "s" / "accuracy_map.npz"), np.load(tmp_path / "d" /
                                                                  "accuracy_map.npz")
    for key in s.files:
        assert np.array_equal(s[key], d[key], equal_nan=s[key].dtype.kind == "f"), key


def test_unreachable_scheduler_is_one_line(capsys):
    # a closed port on loopback: nothing leaves this machine
    status = main(["map", "--range", "0", "0", "--step", "1", "--samples", "11", "--no-plot",
                   "--scheduler", "tcp://127.0.0.1:9", "--scheduler-timeout", "2",
                   "--out", "/tmp/unused-map"])
    err = capsys.readouterr().err
    assert status == 2 and "cannot connect to the Dask scheduler" in err
    assert err.count("\n") == 1


def test_bad_timeout_is_refused_before_connecting():
    with pytest.raises(InputError, match="timeout must be positive"):
        with dist.dask_client("tcp://127.0.0.1:9", timeout=0):
            pass


def test_missing_dask_is_an_input_error(monkeypatch):
    real_import = builtins.__import__

    def fake(name, *args, **kwargs):
        if name == "distributed" or name.startswith("distributed."):
            raise ImportError(name)
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake)
    assert dist.available() is False
    with pytest.raises(InputError, match="pip install 'orthoglide-cas\\[distributed\\]'"):
        with dist.dask_client(workers=1):
            pass


def test_repeated_identical_maps_on_one_client(client):
    """Equal options twice in a row (the scattered options must not be shared and released)."""
    grid = plane_grid("z=0", (-60, 60), 30)
    serial = compute_map(grid, samples=51, chunk=5)
    for _ in range(3):
        _same(serial, compute_map(grid, samples=51, chunk=5, client=client))
