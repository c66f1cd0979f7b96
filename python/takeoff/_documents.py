"""Result documents: the CLI's JSON documents, wrapped for Python.

Every object keeps the document it came from (``.document``, a dict, and
``.json``, the text exactly as the command line's ``--json`` prints it) and
offers the parts a biomechanist works with as pandas DataFrames. Units are
SI throughout, as in the documents: forces in N (``_bw`` columns in body
weights), times in s, angles in deg where the name says ``_deg``.
"""

from __future__ import annotations

import json
from typing import Any, Dict, List, Optional

__all__ = [
    "Document",
    "FitResult",
    "Diagnosis",
    "Ladder",
    "Batch",
    "Table1",
    "Simulation",
]


def _pandas():
    try:
        import pandas as pd  # noqa: PLC0415 (optional dependency)
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError(
            "to_dataframe() needs pandas: pip install pandas"
        ) from e
    return pd


def _numpy():
    import numpy as np  # noqa: PLC0415

    return np


class Document:
    """A result document, as the command line writes it with ``--json``."""

    def __init__(self, text: str, curves: Optional[str] = None):
        self.json: str = text
        self.document: Dict[str, Any] = json.loads(text)
        self._curves = curves

    @property
    def kind(self) -> str:
        """The document's kind (``fit``, ``diagnosis``, ``ladder``, …)."""
        return self.document.get("kind", "")

    def save(self, path: str) -> None:
        """Writes the document to ``path`` (the same bytes as ``--out``)."""
        with open(path, "w", encoding="utf-8") as f:
            f.write(self.json)

    def __repr__(self) -> str:
        return f"<takeoff {self.kind} document>"


def _parameters_frame(fit: Dict[str, Any]):
    pd = _pandas()
    ident = fit.get("identifiability") or {}
    rows = []
    for name, p in (fit.get("parameters") or {}).items():
        ci = p.get("ci95") or [None, None]
        bs = p.get("ci95_bootstrap") or [None, None]
        v = ident.get(name) or {}
        rows.append(
            {
                "name": name,
                "value": p.get("value"),
                "unit": p.get("unit"),
                "free": p.get("free"),
                "stderr": p.get("stderr"),
                "ci95_low": ci[0],
                "ci95_high": ci[1],
                "ci95_bootstrap_low": bs[0],
                "ci95_bootstrap_high": bs[1],
                "at_bound": p.get("at_bound"),
                "source": p.get("source"),
                "identifiability": v.get("verdict"),
                "reason": v.get("reason"),
            }
        )
    return pd.DataFrame(rows).set_index("name")


class _HasCurves(Document):
    def curves(self):
        """The measured and model curves: a DataFrame with ``time_s``,
        ``fx_N``, ``fy_N`` (measured), ``model_fx_N``, ``model_fy_N``, the
        residuals (model − measured) and the same in body weights; for a
        ladder, one block per rung with a ``rung`` column."""
        if self._curves is None:
            raise ValueError(
                "this document carries no curves (it was loaded from a file); "
                "takeoff.simulate(from_result=...) re-simulates its model"
            )
        import io

        return _pandas().read_csv(io.StringIO(self._curves))

    @property
    def curves_csv(self) -> str:
        """The curves as CSV text, exactly as ``--curves FILE.csv`` writes them."""
        if self._curves is None:
            raise ValueError("this document carries no curves (it was loaded from a file)")
        return self._curves


class FitResult(_HasCurves):
    """A fitted model: parameters with intervals and verdicts, the RMSE, the
    minima found, the model's summary."""

    @property
    def fit(self) -> Dict[str, Any]:
        """The fit part of the document (the document itself for a fit)."""
        return self.document

    @property
    def parameters(self) -> Dict[str, float]:
        """Every parameter's value, by name, in SI units (the name says which)."""
        return {n: p["value"] for n, p in self.fit["parameters"].items()}

    @property
    def rmse_N(self) -> float:
        """The root-mean-square error of Fx and Fy together, in N."""
        return self.fit["rmse_N"]

    @property
    def status(self) -> str:
        """``converged``, ``converged_unconfirmed`` or ``not_converged``."""
        s = self.fit.get("status")
        return s if isinstance(s, str) else (s or {}).get("status", str(s))

    def to_dataframe(self):
        """One row per parameter: value, unit, free, standard error, the
        Jacobian and bootstrap 95% intervals, bound, source and the
        identifiability verdict with its reason."""
        return _parameters_frame(self.fit)


class Diagnosis(FitResult):
    """Where a fit fails and which effect is missing."""

    @property
    def fit(self) -> Dict[str, Any]:
        return self.document["fit"]

    @property
    def verdict(self) -> str:
        """The diagnosis's verdict in words."""
        v = self.document.get("verdict")
        return v if isinstance(v, str) else json.dumps(v)

    def candidates(self):
        """The candidate effects, best first: a DataFrame (one row each)."""
        pd = _pandas()
        return pd.json_normalize(self.document.get("candidates") or [])

    def phases(self):
        """Where it fails: bias, RMS and share per phase and component."""
        return _pandas().json_normalize(self.document.get("phases") or [])

    def to_dataframe(self):
        """The candidates, best first (``parameters()`` for the fit's)."""
        return self.candidates()


class Ladder(_HasCurves):
    """Effects added one at a time, each refitted and diagnosed."""

    @property
    def rungs(self) -> List[Dict[str, Any]]:
        """The rungs, first to last, as the document holds them."""
        return self.document.get("rungs") or []

    def to_dataframe(self):
        """One row per rung: the model, its RMSE and BIC, the verdict."""
        pd = _pandas()
        rows = []
        for i, r in enumerate(self.rungs):
            fit = (r.get("diagnosis") or {}).get("fit") or r.get("fit") or {}
            rows.append(
                {
                    "rung": i,
                    "model": fit.get("model"),
                    "effects": ",".join(fit.get("effects") or []),
                    "rmse_N": fit.get("rmse_N"),
                    "bic": fit.get("bic"),
                    "added": r.get("added"),
                }
            )
        return pd.DataFrame(rows).set_index("rung")


class Batch(Document):
    """A squad fitted, one result per jump (``takeoff batch``)."""

    def __init__(self, text: str, folder: Optional[str] = None):
        super().__init__(text)
        self.folder = folder

    @property
    def jumps(self) -> List[Dict[str, Any]]:
        """Each jump: its name, status (``fitted``, ``not-converged``,
        ``failed``, ``kept``), message and result file."""
        return self.document.get("jumps") or []

    def to_dataframe(self):
        """One row per jump: the batch folder's ``summary.csv`` (status,
        RMSE in N, every parameter) when the folder is known, else the
        jumps' statuses."""
        pd = _pandas()
        if self.folder is not None:
            import os

            summary = os.path.join(self.folder, "summary.csv")
            if os.path.exists(summary):
                return pd.read_csv(summary).set_index("trial")
        return pd.DataFrame(self.jumps).set_index("trial")


class Table1(Document):
    """The squad beside the paper's Table 1 (``takeoff table1``)."""

    @property
    def kind(self) -> str:
        return self.document.get("kind", "table1")

    def to_dataframe(self):
        """One row per parameter (by symbol): the unit, the paper's model and
        experimental mean and SD, the squad's, and how many fits determine
        it (``squad_model.n``; ``squad_not_identified`` were left out)."""
        pd = _pandas()
        return pd.json_normalize(self.document.get("rows") or []).set_index("symbol")


class Simulation(Document):
    """One simulated take-off: the summary and the time series."""

    def __init__(self, text: str, series: Dict[str, List[float]]):
        super().__init__(text)
        np = _numpy()
        self.series: Dict[str, Any] = {k: np.asarray(v) for k, v in series.items()}

    @property
    def summary(self) -> Dict[str, Any]:
        """Contact time, x_JUMP, take-off velocity, Δr_MAX, F_MAX, passive peak."""
        return self.document.get("summary", self.document)

    def to_dataframe(self):
        """The time series, one column per quantity (units in the names)."""
        return _pandas().DataFrame(self.series)
