"""The z3 lemmas of the construction (eq. 15) as tables tied to the paper's sentences, and the witnesses of
the printed law next to their numeric replays.

Each lemma of :mod:`omniproof.proofs.construction` checks one sentence of Sec. 3.2 (or the positivity that
Sec. 3.1 asks of the gains): :data:`SENTENCES` quotes them and :data:`LEMMA_SENTENCES` says which lemma
checks which.  :func:`lemma_table` shows the lemmas of (15) as derived and as printed side by side.

A witness is a z3 model on the chain O -> B -> C -> D -> E of (15); z3 has no tanh, so the model states the
error (``x_e``) and the fraction ``eta_1 = eta(|x_e|)`` as two numbers tied only by sign and zero.  The
replay keeps the model's sign and fraction and takes the error magnitude ``artanh(fraction)``, so that
tanh of it is exactly the fraction z3 chose.  :class:`WitnessReport` puts both sets of numbers side by side
with that sentence.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction

from ..util.markdown import Tabular, md_table
from .construction import LEMMA_NAMES, Replay, Witness, _split, replay_witness, witness, witness_chain
from .smt import ProofResult

__all__ = [
    "SENTENCES",
    "LEMMA_SENTENCES",
    "WITNESS_SENTENCE",
    "LemmaTable",
    "lemma_table",
    "WitnessReport",
    "witness_report",
    "chain_witness_report",
]

#: The sentences of the paper the lemmas check, by key: (section, words).
SENTENCES: dict[str, tuple[str, str]] = {
    "M": (
        "3.2",
        "we can make a line through B and in parallel with v_x, which goes through the constrained boundary with "
        "a point of intersection M. Take BC = eta_1(|x_e|) BM, then, we can get the expression of k_x.",
    ),
    "N": (
        "3.2",
        "And construct another line going through C and in parallel with v_y, there will be another intersection "
        "N in the constrained boundary, then make CD = eta_2(|y_e|) CN. It is easy to get the expression of k_y.",
    ),
    "P": ("3.2", "We can use the same thought to define P and DE = eta_3(|theta_e|) DP."),
    "eta": (
        "3.2",
        "Define a function eta(x) which has three features: eta(x) in [0, 1] for x in [0, inf), eta(x) is "
        "non-decreasing and eta(0) = 0, eta(inf) = 1.",
    ),
    "gains": ("3.1", "Where k_x, k_y, k_theta are positive time-varying parameters"),
}

_STEP_SENTENCE = {"C": "M", "D": "N", "E": "P"}
_KIND_SENTENCES = {
    "closed": ("{s}",),
    "strict": ("{s}", "eta"),
    "nonneg": ("{s}", "gains"),
    "pos": ("{s}", "gains"),
    "pos-closed": ("eta", "gains"),
}


def _sentences_of(name: str) -> tuple[str, ...]:
    step, kind = _split(name)
    return tuple(k.format(s=_STEP_SENTENCE[step]) for k in _KIND_SENTENCES[kind])


#: Lemma name -> keys of :data:`SENTENCES` it checks.
LEMMA_SENTENCES: dict[str, tuple[str, ...]] = {n: _sentences_of(n) for n in LEMMA_NAMES}

#: Why a witness's z3 values and its replayed inputs differ (see the module docstring).
WITNESS_SENTENCE = (
    "z3 has no tanh: its model gives each error (x_e, y_e, theta_e) and its fraction eta = eta(|error|) as two "
    "numbers tied only by sign and zero, and one eta = tanh serves all three slots; the replay keeps the "
    "model's sign and fraction and takes |error| = artanh(fraction), so that tanh(|error|) is exactly the "
    "fraction z3 chose."
)
_CLIP_SENTENCE = (
    "With eta(x) = min(x, 1) z3 states |error| = fraction itself (errors in [-1, 1]), so the replay uses the "
    "model's values unchanged."
)


def _strip_variant(statement: str) -> str:
    """The statement without its ``[derived] ``/``[printed] `` tag (the tables name the variant)."""
    return statement.replace("[derived] ", "").replace("[printed] ", "")


@dataclass(frozen=True, repr=False)
class LemmaTable(Tabular):
    """The step lemmas of (15) for the derived and the printed law, each with the sentences it checks.

    Attributes
    ----------
    derived, printed : mapping of str to ProofResult
        :func:`omniproof.proofs.construction.all_lemmas` of each variant, by lemma name.
    """

    derived: Mapping[str, ProofResult]
    printed: Mapping[str, ProofResult]

    def rows(self) -> list[tuple[str, str, str, str, str]]:
        """``(lemma, sentence keys, statement (derived), derived status, printed status)`` in lemma order."""
        return [
            (
                n,
                ", ".join(LEMMA_SENTENCES[n]),
                _strip_variant(self.derived[n].statement),
                self.derived[n].status,
                self.printed[n].status,
            )
            for n in LEMMA_NAMES
        ]

    def table(self) -> str:
        """Plain text: lemma, sentences, derived and printed z3 status."""
        lines = [f"{'lemma':<19} {'sentences':<10} {'derived':<15} printed"]
        lines += [f"{n:<19} {keys:<10} {d:<15} {p}" for n, keys, _, d, p in self.rows()]
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown: the quoted sentences, then a table of lemma, sentence, statement and both statuses."""
        quotes = [f'- **[{k}]** Sec. {sec}: "{text}"' for k, (sec, text) in SENTENCES.items()]
        head = ["lemma", "checks", "z3 obligation (derived law)", "(15) derived", "(15) printed"]
        rows = [
            [f"`{n}`", ", ".join(f"[{k}]" for k in keys.split(", ")), stmt, d, p] for n, keys, stmt, d, p in self.rows()
        ]
        note = (
            "For the printed law the E step uses eta_2(|theta_e|) and k_theta = eta (P_w - Q_w) (no /theta_e); "
            "the C and D steps use d Q_w in place of d |Q_w|."
        )
        return "\n".join(quotes) + "\n\n" + md_table(head, rows) + "\n\n" + note


def lemma_table(derived: Mapping[str, ProofResult], printed: Mapping[str, ProofResult]) -> LemmaTable:
    """A :class:`LemmaTable` of the two variants' lemmas (each must hold every name of ``LEMMA_NAMES``)."""
    for label, lem in (("derived", derived), ("printed", printed)):
        missing = [n for n in LEMMA_NAMES if n not in lem]
        if missing:
            raise ValueError(f"{label} must hold every lemma of LEMMA_NAMES; missing {', '.join(missing)}")
    return LemmaTable(dict(derived), dict(printed))


_SLOTS = (("x_e", "eta_x", "eta_1"), ("y_e", "eta_y", "eta_2"), ("theta_e", "eta_theta", "eta_3"))


def _num(x: float) -> str:
    return f"{x:.6g}"


@dataclass(frozen=True, repr=False)
class WitnessReport(Tabular):
    """A witness of the printed law (or the chain), its z3 model next to the replayed inputs, and the replay.

    Attributes
    ----------
    witness : Witness
    replay : Replay
    """

    witness: Witness
    replay: Replay

    @property
    def violated(self) -> bool:
        """The replayed numbers break the lemma's conclusion."""
        return self.replay.violated

    def side_by_side(self) -> list[tuple[str, str, str, str]]:
        """Rows ``(quantity, z3 model, replay input, how the replay value follows)``."""
        w, i = self.witness, self.replay.inputs
        model = w.result.model or {}
        rows = []
        for err, fkey, slot in _SLOTS:
            f = float(Fraction(model[fkey]))
            if i[err] == 0.0:
                how = "zero in both (fraction 0)"
            elif w.eta == "tanh":
                how = f"sign of z3's {err}, magnitude artanh({model[fkey]}) = {_num(math.atanh(f))}"
            else:
                how = f"z3's value ({err} = fraction for eta = min(x, 1))"
            rows.append((err, model[err], _num(i[err]), how))
            fe = math.tanh(abs(i[err])) if w.eta == "tanh" else min(abs(i[err]), 1.0)
            rows.append((f"{slot} = eta(|{err}|)", model[fkey], _num(fe), f"{w.eta}(|{err}|) of the replay input"))
        rows.append(("omega_r", model["omega_r"], _num(i["omega_r"]), "the same"))
        rows.append(("v_xr, v_yr", "0, 0 (fixed)", f"{_num(i['v_xr'])}, {_num(i['v_yr'])}", "the same"))
        rows.append(("V, d", "2, 7/10 (fixed)", f"{_num(i['V'])}, {_num(i['d'])}", "Sec. 4"))
        rows.append(("k_t", "not a variable", _num(i["k_t"]), "Sec. 4 (no effect with v_xr = v_yr = 0)"))
        return rows

    def measured_line(self) -> str:
        """The replay's loads ``(|v_x| + |v_y| + d|omega|)/V`` of B, C, D, E and its gains, rounded."""
        m = self.replay.measured
        loads = ", ".join(f"{k[5:]} {m[k]:.4f}" for k in ("load_B", "load_C", "load_D", "load_E"))
        gains = ", ".join(f"{k} {m[k]:.4f}" for k in ("k_x", "k_y", "k_theta"))
        return f"replay through omniproof.control: loads {loads}; gains {gains}; conclusion violated: {self.violated}"

    def title(self) -> str:
        w = self.witness
        return f"{w.lemma} [{w.variant}], eta = {w.eta}: {_strip_variant(w.result.statement)}"

    def table(self) -> str:
        """Plain text: title, the side-by-side rows, the replay line."""
        rows = self.side_by_side()
        wq = max(len("quantity"), *(len(r[0]) for r in rows))
        wm = max(len("z3 model"), *(len(r[1]) for r in rows))
        wr = max(len("replay"), *(len(r[2]) for r in rows))
        lines = [self.title(), f"{'quantity':<{wq}}  {'z3 model':<{wm}}  {'replay':<{wr}}  why"]
        lines += [f"{q:<{wq}}  {m:<{wm}}  {r:<{wr}}  {h}" for q, m, r, h in rows]
        lines.append(self.measured_line())
        return "\n".join(lines)

    def markdown(self) -> str:
        """Markdown: title, the sentence that explains the difference, the side-by-side table, the replay."""
        why = WITNESS_SENTENCE if self.witness.eta == "tanh" else _CLIP_SENTENCE
        table = md_table(["quantity", "z3 model (exact)", "replay input", "why"], self.side_by_side())
        return f"**{self.title()}**\n\n{why}\n\n{table}\n\n{self.measured_line()}"


def witness_report(
    name: str, variant: str = "printed", *, eta: str = "tanh", extra: str = "", timeout_ms: int = 20_000
) -> WitnessReport:
    """Search the witness of lemma ``name`` (:func:`omniproof.proofs.construction.witness`) and replay it.

    Raises ValueError when z3 finds no witness of that shape (nothing to replay).
    """
    w = witness(name, variant, eta=eta, extra=extra, timeout_ms=timeout_ms)
    return WitnessReport(w, replay_witness(w))


def chain_witness_report(variant: str = "printed", *, eta: str = "tanh", timeout_ms: int = 20_000) -> WitnessReport:
    """The whole-chain witness (:func:`omniproof.proofs.construction.witness_chain`: B inside, E outside), replayed."""
    w = witness_chain(variant, eta=eta, timeout_ms=timeout_ms)
    return WitnessReport(w, replay_witness(w))
