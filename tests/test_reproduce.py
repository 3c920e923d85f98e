"""``omniproof reproduce`` (Sec. 4): JSON keys, figures, determinism, the eta sensitivity table."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from omniproof.cli import main
from omniproof.simulation import sec4 as reproduce


@pytest.fixture(scope="module")
def json_out(tmp_path_factory):
    out = tmp_path_factory.mktemp("sec4")
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        code = main(["reproduce", "--fast", "--json", "--out", str(out)])
    assert code == 0
    return json.loads(buf.getvalue())


def test_reproduce_json_keys(json_out):
    for key in ("kt", "max_load", "max_wheel_speed", "final_error", "lyapunov_nonincreasing", "figures"):
        assert key in json_out, key
    assert f"{json_out['kt']:.4e}" == "1.6203e-04"
    assert len(json_out["final_error"]) == 3
    assert isinstance(json_out["lyapunov_nonincreasing"], bool)
    assert json_out["eta"] == "tanh" and json_out["variant"] == "derived"
    assert 0 < json_out["max_load"] <= 1.0
    assert math.isclose(json_out["max_wheel_speed"], json_out["max_load"] * 2.0, rel_tol=1e-12)


def test_reproduce_writes_png_figures(json_out):
    figs = json_out["figures"]
    assert set(figs) == {"fig3_trajectory_errors", "fig4_inputs", "load", "wheel_speeds"}
    for path in figs.values():
        data = Path(path).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_reproduce_text_output(tmp_path, capsys):
    assert main(["reproduce", "--fast", "--out", str(tmp_path), "--variant", "printed", "--eta", "exp"]) == 0
    out = capsys.readouterr().out
    assert "Sec. 4 (printed law, eta = exp" in out and "k_t = 1.6203e-04" in out


def test_reproduce_bad_eta_exit_2(capsys):
    assert main(["reproduce", "--eta", "sigmoid"]) == 2
    assert "sigmoid" in capsys.readouterr().err


def test_run_sec4_deterministic():
    reproduce._run_cached.cache_clear()
    a = reproduce.summarize(reproduce.run_sec4(eta="rational", T=5.0))
    reproduce._run_cached.cache_clear()
    b = reproduce.summarize(reproduce.run_sec4(eta="rational", T=5.0))
    assert a == b


def test_eta_sensitivity_table():
    es = reproduce.eta_sensitivity()
    assert [r.eta for r in es.rows] == ["tanh", "rational", "exp"]
    loads = [r.max_load for r in es.rows]
    assert len(set(round(v, 6) for v in loads)) == 3  # eta changes the peak load
    assert all(r.converged and r.inside for r in es.rows)
    assert es.table().splitlines()[0].startswith("eta")


def test_run_sec4_validation():
    with pytest.raises(ValueError, match="eta must be one of"):
        reproduce.run_sec4(eta="x")
    with pytest.raises(ValueError, match="dt must be finite and > 0"):
        reproduce.run_sec4(dt=0.0)


def test_summarize_flags_failures():
    """summarize() can report each check failing: a short horizon does not converge, the printed law of
    eq. (15) leaves the octahedron and raises V (k_theta < 0 for theta_e < 0)."""
    import math as m

    import numpy as np

    from omniproof.model.references import SinusoidReference
    from omniproof.simulation.closed_loop import simulate

    short = reproduce.summarize(reproduce.run_sec4(T=1.0))
    assert not short.converged and math.isnan(short.time_to_tol)
    amp = np.array([0.0, 0.0, 100.0]).reshape(3, 1, 1)  # omega_r ~ -1, v_xr = v_yr = 0
    ref = SinusoidReference(amp, np.full((3, 1, 1), 0.01), np.array([0, 0, m.pi]).reshape(3, 1, 1), np.zeros(3))
    th = float(ref.evaluate(0.0).theta_r[0])
    run = simulate(ref, (-1.0, 0.0, th + 0.5), V=2.0, d=0.7, kt=0.05, variant="printed", dt=1e-2, T=1.0)
    s = reproduce.summarize(run)
    assert not s.inside and s.max_load > 1.0
    assert not s.lyapunov_nonincreasing and s.min_gains[2] < 0


def test_reproduce_unwritable_out_exit_2(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert main(["reproduce", "--fast", "--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert "out_dir must be a directory that can be created" in err and err.count("\n") == 1
