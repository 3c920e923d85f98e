"""montecarlo --dask: chunks as Dask tasks merge to the serial campaign's JSON (omniproof.simulation.dask_campaign)."""

from __future__ import annotations

import json
import sys

import pytest

from omniproof.cli import main
from omniproof.simulation import montecarlo as mc
from omniproof.simulation.dask_campaign import default_chunks, run_dask

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def cluster():
    """A local cluster of 2 workers (threads of this process: quick to start; the tasks are the same)."""
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None
    ) as lc:  # fmt: skip
        yield lc


def test_dask_merge_equals_serial_json(cluster):
    """Every statistic, worst case and field equals the serial run's; only the 'dask' entry is added."""
    serial = mc.run_campaign(18, 5, variant="printed", horizon=2.0).to_dict()
    out = run_dask(5, 18, chunks=4, address=cluster.scheduler_address, variant="printed", horizon=2.0)
    engine = out.pop("dask")
    assert engine["tasks"] == 4 and engine["workers"] == 2
    assert json.dumps(out, indent=2) == json.dumps(serial, indent=2)


def test_cli_dask_json_equals_serial(cluster, capsys):
    argv = ["montecarlo", "--samples", "8", "--seed", "3", "--horizon", "1", "--json"]
    assert main(argv) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main([*argv, "--chunks", "3", "--dask", cluster.scheduler_address]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out.pop("dask")["scheduler"] == cluster.scheduler_address
    assert out == serial


def test_dask_missing_is_one_line_exit_2(monkeypatch, capsys):
    """Without the omniproof[dask] extra (import fails), --dask is bad input: one line, exit code 2."""
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    assert main(["montecarlo", "--samples", "4", "--horizon", "1", "--dask"]) == 2
    err = capsys.readouterr().err
    assert "pip install 'omniproof[dask]'" in err and err.count("\n") == 1


def test_dask_bad_options_rejected_before_a_cluster_starts(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "distributed", None)  # a cluster would fail: validation must come first
    assert main(["montecarlo", "--samples", "4", "--dask", "--chunks", "5"]) == 2
    assert "chunks must be <= samples = 4" in capsys.readouterr().err
    with pytest.raises(ValueError, match="horizon must be a positive integer multiple of dt"):
        run_dask(0, 4, horizon=1.005)
    assert main(["montecarlo", "--samples", "4", "--dask", "--chunk", "1"]) == 2
    assert "--chunk does not apply with --dask" in capsys.readouterr().err
    assert [default_chunks(n) for n in (1, 2500, 2501, 10_000, 10**6)] == [1, 1, 2, 4, 400]
