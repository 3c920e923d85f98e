"""One law, three forms (issue 11): the z3 terms that are proved, the numpy law that is simulated and the sympy
derivation of eq. (15) agree at every solver witness and at random points; a changed form is caught."""

from __future__ import annotations

import numpy as np
import pytest

from omniproof.proofs import law_forms
from omniproof.proofs.law_forms import FORMS, law_agreement, numpy_form, random_states, witness_states


@pytest.mark.parametrize("variant", ["derived", "printed"])
def test_z3_numpy_and_sympy_forms_agree(variant):
    a = law_agreement(variant, n_random=300)
    assert a.forms == ("numpy", "z3", "sympy") and a.agree, a.worst
    assert a.n_witness == 16  # 15 lemmas of the construction and the witness on the whole chain
    assert all(v < 1e-12 for d in a.max_diff.values() for v in d.values())


def test_witness_states_put_the_lemma_point_where_the_step_starts():
    """A D-step lemma's Q becomes the state's C (x_e = 0, eta_1 = 0: C = B = Q)."""
    from omniproof.proofs.construction import lemma

    r = lemma("D-closed", "printed")  # a counterexample: Q closed, D outside
    (st,) = witness_states([r])
    q = [float(__import__("fractions").Fraction(r.witness[k])) for k in ("Q_x", "Q_y", "Q_w")]
    assert np.allclose(st.B(), np.array(q)[:, None], rtol=1e-12, atol=1e-12) and st.x_e[0] == 0
    out = numpy_form(st, "printed")
    load_D = (abs(out["v_x"][0]) + abs(out["v_y"][0]) + st.d[0] * abs(q[2])) / st.V[0]
    assert load_D > 1  # the replay leaves the octahedron, as z3 said


def test_a_changed_form_is_caught(monkeypatch):
    """Mutation: a form whose omega is off by 1e-6 (or whose v_y drops the |.| of (15)) disagrees."""

    def shifted(st, variant):
        out = numpy_form(st, variant)
        return out | {"omega": out["omega"] + 1e-6}

    monkeypatch.setitem(FORMS, "shifted", shifted)
    a = law_agreement("derived", n_random=50, forms=("numpy", "shifted"))
    assert not a.agree and a.worst["output"] == "omega"

    real = numpy_form

    def no_abs(st, variant):  # the derived numpy law evaluated with the printed v_y: d*omega_B for d|omega_B|
        out = real(st, variant)
        printed = real(st, "printed")
        return out | {"v_y": printed["v_y"]}

    monkeypatch.setitem(FORMS, "numpy", no_abs)
    assert not law_agreement("derived", n_random=200, forms=("numpy", "z3")).agree


def test_register_form_refuses_a_second_form_with_the_same_name(monkeypatch):
    monkeypatch.setattr(law_forms, "FORMS", dict(FORMS))
    law_forms.register_form("copy", numpy_form)
    law_forms.register_form("copy", numpy_form)  # the same function again is fine
    with pytest.raises(ValueError, match="registered already"):
        law_forms.register_form("copy", lambda st, v: {})


def test_random_states_keep_B_inside():
    st = random_states(500, seed=3)
    bx, by, bw = st.B()
    assert np.all((np.abs(bx) + np.abs(by) + st.d * np.abs(bw)) / st.V < 1 + 1e-12)


def test_a_form_built_for_one_robot_is_compared_on_that_robots_states(monkeypatch):
    """A per-robot form (as ray casting on one base will be) sees only states with the robot's V, d."""
    seen = []

    def one_robot(st, variant):
        seen.append((set(np.unique(st.V)), set(np.unique(st.d))))
        return numpy_form(st, variant)

    monkeypatch.setitem(FORMS, "one-robot", one_robot)
    a = law_agreement("derived", n_random=50, forms=("numpy", "one-robot"), robot=(2.0, 0.7))
    assert a.agree and a.n_witness == 0 and seen == [({2.0}, {0.7})]
