"""takeoff: explain a long-jump take-off from its force-plate record.

The models of Seyfarth, Friedrichs, Wank & Blickhan (1999), *Dynamics of the
long jump* (J. Biomech. 32:1259-1267) — a point mass on a leg spring, the
same with a leg that lengthens with the leg angle, and the two-mass model
with a swing mass that makes the passive impact peak — as composable
physical effects, fitted to measured ground reaction forces.

This package calls the same library as the ``takeoff`` command line and
returns the same JSON documents, byte for byte for the same seed. Keyword
arguments are the command line's options with ``-`` written ``_``
(``--angle-tolerance`` is ``angle_tolerance=``); ``set`` is a dict.

Units are SI everywhere, as the names say: forces in N (``_bw`` in body
weights), times in s, velocities in m/s, angles in deg where a name ends in
``_deg``; the leg stiffness ``k`` in N/m.

Example::

    import takeoff
    fit = takeoff.fit("fixtures/trials/demo.csv", model="two-mass", seed=1)
    print(fit.rmse_N)                     # N
    print(fit.to_dataframe()[["value", "unit", "identifiability"]])
    d = takeoff.diagnose("fixtures/trials/demo.csv", model="spring-mass")
    print(d.verdict)

Long calls release the GIL; Ctrl-C stops them with ``KeyboardInterrupt``.
"""

from __future__ import annotations

import io
import json
import os
import sys
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Union

from . import _native
from ._documents import (
    Batch,
    Diagnosis,
    Document,
    FitResult,
    Ladder,
    Simulation,
    Table1,
)
from .errors import BadInput, TakeoffError

__all__ = [
    "Trial",
    "read_trial",
    "fit",
    "diagnose",
    "ladder",
    "simulate",
    "batch",
    "table1",
    "load",
    "c3d_plates",
    "convert",
    "FitResult",
    "Diagnosis",
    "Ladder",
    "Simulation",
    "Batch",
    "Table1",
    "Document",
    "BadInput",
    "TakeoffError",
    "__version__",
]

__version__: str = _native.version()

PathLike = Union[str, "os.PathLike[str]"]
Progress = Union[bool, Callable[[Dict[str, Any]], None], None]

# The reading options of a trial file, as the command line names them.
_READ_KEYS = ("plate", "travel", "columns", "rate", "delimiter", "contact", "baseline")


class Trial:
    """A trial: forces on the athlete over time, with the touch-down state.

    Make one with :func:`read_trial` (a CSV with its sidecar JSON, a text or
    OpenSim file, or a C3D) or :meth:`Trial.from_arrays` (numpy arrays, e.g.
    from ezc3d or Kinetics Toolkit). Pass it to :func:`fit`,
    :func:`diagnose` or :func:`ladder` in place of a path.

    Attributes (read once, when the trial is made):

    * ``time_s``, ``fx_N``, ``fy_N`` — numpy arrays of the samples (s, N;
      Fx along the direction of travel, Fy up, force on the athlete);
    * ``contact`` — the detected contact: ``touchdown_s``, ``takeoff_s``,
      ``contact_time_s``, thresholds and the noise floor (N);
    * ``touchdown`` — the touch-down state the model starts from
      (``mass_kg``, ``vx_m_s``, ``vy_m_s``, ``leg_length_m``,
      ``angle_of_attack_deg``), with ``sources`` saying where each came from;
    * ``warnings`` — what the reader noticed (clipping, a zero-thresholded
      plate, a reversed axis), as sentences.
    """

    def __init__(self, source: Dict[str, Any], options: Dict[str, Any]):
        self._source = source
        self._options = options
        info = json.loads(_native.read(source, options))
        np = _numpy()
        self.name: str = info["trial"]
        self.time_s = np.asarray(info["time_s"], dtype=float)
        self.fx_N = np.asarray(info["fx_N"], dtype=float)
        self.fy_N = np.asarray(info["fy_N"], dtype=float)
        self.contact: Dict[str, float] = info["contact"]
        self.touchdown: Dict[str, float] = info["touchdown"]
        self.sources: Dict[str, Any] = info["sources"]
        self.warnings = list(info["warnings"])

    @classmethod
    def from_arrays(
        cls,
        time_s: Sequence[float],
        fx_N: Sequence[float],
        fy_N: Sequence[float],
        *,
        mass_kg: Optional[float] = None,
        vx_m_s: Optional[float] = None,
        vy_m_s: Optional[float] = None,
        leg_length_m: Optional[float] = None,
        angle_of_attack_deg: Optional[float] = None,
        name: str = "arrays",
        sidecar: Optional[Mapping[str, Any]] = None,
        **options: Any,
    ) -> "Trial":
        """A trial from arrays in memory.

        ``time_s`` in s (uniform, increasing), ``fx_N`` the horizontal force
        on the athlete in N (+ in the running direction), ``fy_N`` the
        vertical force in N (+ up). The touch-down state as a sidecar JSON
        holds it: ``mass_kg`` (kg), ``vx_m_s`` and ``vy_m_s`` (m/s, the
        c.g.'s velocity at touch-down), ``leg_length_m`` (m),
        ``angle_of_attack_deg`` (deg); any other sidecar key in ``sidecar``.
        ``name`` is what messages and documents call the trial. The samples
        are checked as a trial file's are (a value that is not finite, times
        that are not uniform, forces that are not newtons for the mass);
        ``options`` are the reading options (``contact``, ``baseline``,
        ``set``).

        Arrays written from a trial CSV in takeoff's own form give the same
        trial as the file, so the same documents when ``name`` is its path.

        Example::

            import numpy as np, takeoff
            t = np.arange(0, 0.3, 0.001)
            trial = takeoff.Trial.from_arrays(t, fx, fy, mass_kg=73.5,
                vx_m_s=8.2, vy_m_s=-0.25, leg_length_m=1.19,
                angle_of_attack_deg=65.0, name="jump 7")
        """
        meta: Dict[str, Any] = dict(sidecar or {})
        for key, value in (
            ("mass_kg", mass_kg),
            ("leg_length_m", leg_length_m),
            ("angle_of_attack_deg", angle_of_attack_deg),
        ):
            if value is not None:
                meta[key] = float(value)
        if vx_m_s is not None or vy_m_s is not None:
            if vx_m_s is None or vy_m_s is None:
                raise BadInput(
                    "Trial.from_arrays(): give both vx_m_s and vy_m_s (the touch-down velocity), or neither"
                )
            meta["touchdown_velocity_m_s"] = [float(vx_m_s), float(vy_m_s)]
        np = _numpy()
        source = {
            "arrays": {
                "name": str(name),
                "time_s": np.asarray(time_s, dtype=float).tolist(),
                "fx_N": np.asarray(fx_N, dtype=float).tolist(),
                "fy_N": np.asarray(fy_N, dtype=float).tolist(),
                "sidecar": json.dumps(meta),
            }
        }
        return cls(source, _read_options(options))

    def __repr__(self) -> str:
        c = self.contact
        return (
            f"<takeoff.Trial {self.name}: {len(self.time_s)} samples, contact "
            f"{c.get('touchdown_s', float('nan')):.3f}-{c.get('takeoff_s', float('nan')):.3f} s>"
        )


def read_trial(path: PathLike, **options: Any) -> Trial:
    """Reads a trial file: a CSV (``time_s, fx_N, fy_N``) with its sidecar
    JSON, a text or OpenSim file (``columns=``), or a C3D (``plate=``).

    Options, as the command line's: ``plate`` (int, from 1), ``travel``
    (``"+y"``…), ``columns`` (a mapping, docs/formats.md), ``rate`` (Hz),
    ``delimiter``, ``contact`` (int, from 1), ``baseline`` (N), ``set``
    (a dict of touch-down values that replace the sidecar's, e.g.
    ``set={"angle_of_attack_deg": 62}``).

    Example::

        trial = takeoff.read_trial("fixtures/trials/demo.csv")
        print(trial.contact["contact_time_s"], trial.touchdown["mass_kg"])
    """
    return Trial({"path": os.fspath(path)}, _read_options(options))


def _read_options(options: Mapping[str, Any]) -> Dict[str, Any]:
    unknown = [k for k in options if k not in _READ_KEYS and k != "set"]
    if unknown:
        raise TypeError(
            "read_trial() got unexpected keyword argument(s) "
            + ", ".join(unknown)
            + "; reading options: "
            + ", ".join(_READ_KEYS + ("set",))
        )
    return {k: v for k, v in options.items() if v is not None}


def _source(trial: Union[Trial, PathLike], options: Dict[str, Any]) -> Dict[str, Any]:
    """The native call's trial source; a Trial's reading options join the
    call's (the call's win)."""
    if isinstance(trial, Trial):
        for k, v in trial._options.items():
            if k == "set":
                merged = dict(v)
                merged.update(options.get("set") or {})
                options["set"] = merged
            else:
                options.setdefault(k, v)
        return trial._source
    return {"path": os.fspath(trial)}


def _numpy():
    import numpy as np

    return np


def _progress(progress: Progress) -> Optional[Callable[[Dict[str, Any]], None]]:
    if progress is True:
        return _print_progress
    if progress in (None, False):
        return None
    if not callable(progress):
        raise TypeError("progress= takes True, False or a callable of one dict")
    return progress


def _print_progress(event: Dict[str, Any]) -> None:
    stage = event.get("stage")
    if stage == "ga":
        text = f"GA generation {event['generation'] + 1}, best cost {event['best_cost']:.4g}"
    elif stage == "refinement":
        text = f"refinement: start {event['start']}/{event['of']}"
        if event.get("runs", 1) > 1:
            text = f"run {event['run']}/{event['runs']}: " + text
    elif stage == "profile":
        text = f"profile of {event['parameter']}: {event['done']}/{event['of']}"
    elif stage == "jump":
        text = f"{event['trial']}: {event['status']}"
    else:
        text = str(stage)
    sys.stderr.write("\r\x1b[K" + text)
    sys.stderr.flush()


def _clean(kwargs: Dict[str, Any]) -> Dict[str, Any]:
    return {k: v for k, v in kwargs.items() if v is not None}


def fit(
    trial: Union[Trial, PathLike],
    *,
    model: Optional[str] = None,
    effects: Optional[Union[str, Sequence[str]]] = None,
    set: Optional[Mapping[str, float]] = None,
    free: Optional[Union[str, Sequence[str]]] = None,
    seed: Optional[int] = None,
    bootstrap: Optional[int] = None,
    progress: Progress = False,
    **options: Any,
) -> FitResult:
    """Fits a model to one trial (``takeoff fit``): a genetic algorithm, then
    Levenberg–Marquardt from its best basins; parameters with bootstrap and
    Jacobian 95% intervals, identifiability verdicts, the RMSE, AIC/BIC.

    ``trial`` is a path or a :class:`Trial`. ``model`` is a preset
    (``"spring-mass"``, ``"spring-mass-lengthening"``, ``"two-mass"``, the
    default) or ``effects`` a list (``["leg-spring", "leg-lengthening",
    "cop-shift"]``). ``set`` fixes values (touch-down state or effect
    parameters, in the unit of the name: ``{"k": 15000}`` is N/m); ``free``
    lists the parameters to fit (``"+vy_m_s"`` adds, ``"-d"`` removes).
    ``seed`` (default 1) makes the result reproducible; ``bootstrap``
    (default 200, 0 to skip) sets the replicates of the intervals.

    Other options, as the command line's (``--name`` is ``name=``):
    ``weights`` (Fx, Fy), ``margin`` (s), ``population``, ``generations``,
    ``starts``, ``restarts``, ``patience``, ``timing``, ``angle_tolerance``
    (deg), ``vy_tolerance`` (m/s), ``symmetric_stance``, ``profile`` (names),
    ``profile_points``, ``take_off`` (``"ground-force"``, the default, or the
    paper's ``"leg-force"``), and the reading options of :func:`read_trial`.
    ``progress=True`` prints the progress on stderr; a callable gets each
    step as a dict.

    Returns a :class:`FitResult`: ``.rmse_N``, ``.parameters``,
    ``.to_dataframe()``, ``.curves()``, ``.json`` (the document as
    ``takeoff fit --out`` writes it).

    Example::

        >>> import takeoff
        >>> r = takeoff.fit("fixtures/trials/demo.csv", model="two-mass")
        >>> round(r.rmse_N, 1)            # N
        >>> r.to_dataframe().loc["k", ["value", "unit"]]
    """
    opts = _clean(dict(options, model=model, effects=effects, set=set, free=free, seed=seed, bootstrap=bootstrap))
    source = _source(trial, opts)
    text, curves = _native.fit(source, opts, _progress(progress))
    _end_progress(progress)
    return FitResult(text, curves)


def diagnose(
    trial: Union[Trial, PathLike],
    *,
    model: Optional[str] = None,
    effects: Optional[Union[str, Sequence[str]]] = None,
    set: Optional[Mapping[str, float]] = None,
    free: Optional[Union[str, Sequence[str]]] = None,
    seed: Optional[int] = None,
    refit: Optional[int] = None,
    progress: Progress = False,
    **options: Any,
) -> Diagnosis:
    """Fits a model and says where it fails and which physical effect is
    missing (``takeoff diagnose``): the residual by phase, the peaks, the
    noise floor, the candidate effects ranked with their reasons, the force
    the model lacks and what it follows, and a verdict.

    Takes the options of :func:`fit`, and ``refit`` (how many of the
    best-screened candidates to refit; default 3).

    Returns a :class:`Diagnosis`: ``.verdict``, ``.candidates()``,
    ``.phases()``, ``.curves()``, and the fit's ``.to_dataframe()``.

    Example::

        >>> d = takeoff.diagnose("fixtures/trials/demo.csv", model="spring-mass")
        >>> d.verdict                       # which effect is missing
        >>> d.candidates()[["effect", "significant"]]
    """
    opts = _clean(dict(options, model=model, effects=effects, set=set, free=free, seed=seed, refit=refit))
    source = _source(trial, opts)
    text, curves = _native.diagnose(source, opts, _progress(progress))
    _end_progress(progress)
    return Diagnosis(text, curves)


def ladder(
    trial: Union[Trial, PathLike],
    *,
    start: Optional[str] = None,
    start_effects: Optional[Union[str, Sequence[str]]] = None,
    paper: Optional[bool] = None,
    max_added: Optional[int] = None,
    set: Optional[Mapping[str, float]] = None,
    seed: Optional[int] = None,
    progress: Progress = False,
    **options: Any,
) -> Ladder:
    """Adds the missing effect, refits, diagnoses again, until the residual
    is noise (``takeoff ladder``): the error falling rung by rung.

    ``start`` is the first rung's model (the command line's ``--from``; a
    preset or a comma-separated list of effects; default spring-mass), or
    ``start_effects`` a list; ``paper=True`` walks the paper's fixed ladder
    (spring-mass → spring-mass-lengthening → two-mass); ``max_added`` (default
    4) bounds the effects added. The other options are :func:`fit`'s.

    Returns a :class:`Ladder`: ``.rungs``, ``.to_dataframe()`` (one row per
    rung: model, RMSE in N, BIC), ``.curves()`` (every rung's model curve).

    Example::

        >>> l = takeoff.ladder("fixtures/trials/demo.csv", paper=True)
        >>> l.to_dataframe()[["model", "rmse_N"]]
    """
    opts = _clean(
        dict(options, start=start, start_effects=start_effects, paper=paper, max_added=max_added, set=set, seed=seed)
    )
    source = _source(trial, opts)
    text, curves = _native.ladder(source, opts, _progress(progress))
    _end_progress(progress)
    return Ladder(text, curves)


def simulate(
    model: Optional[str] = None,
    *,
    effects: Optional[Union[str, Sequence[str]]] = None,
    from_result: Optional[Union[Document, PathLike]] = None,
    rung: Optional[int] = None,
    dt: float = 0.0005,
    take_off: Optional[str] = None,
    **params: float,
) -> Simulation:
    """Simulates one take-off (``takeoff simulate``).

    ``model`` is a preset (default ``"two-mass"``) or ``effects`` a list;
    every parameter is a keyword in the unit of its name (``k=15000`` N/m,
    ``angle_of_attack_deg=62``, ``vx_m_s=8.2``); the others take the paper's
    means. ``from_result`` re-simulates a fitted result (a
    :class:`FitResult`, :class:`Diagnosis`, :class:`Ladder` or the path of
    its JSON) at its fitted values, the keywords over them (a ladder's last
    rung, or ``rung``, counted from 0, as ``--rung``). ``dt`` is the
    step of the time series in s. ``take_off`` is when the foot leaves the
    ground: ``"ground-force"`` (the vertical GRF returns to zero; the
    default, or a result's own criterion) or ``"leg-force"`` (the paper's).

    Returns a :class:`Simulation`: ``.summary`` (contact time in s, x_JUMP
    in m, take-off velocity, Δr_MAX in m, F_MAX in N, the passive peak) and
    ``.series`` (numpy arrays by column: ``time_s``, ``fx_N``, ``fy_N``, the
    c.g. position and the leg), ``.to_dataframe()``.

    Example::

        >>> s = takeoff.simulate("two-mass", k=15000, angle_of_attack_deg=62)
        >>> s.summary["x_jump_m"]
        >>> s.series["fy_N"].max()
    """
    opts: Dict[str, Any] = {"set": dict(params)}
    if model is not None:
        opts["model"] = model
    if effects is not None:
        opts["effects"] = effects
    if take_off is not None:
        opts["take_off"] = take_off
    from_text = None
    if from_result is not None:
        if isinstance(from_result, Document):
            from_text = from_result.json
        else:
            with open(os.fspath(from_result), encoding="utf-8") as f:
                from_text = f.read()
    text, series = _native.simulate(opts, from_text, dt, rung)
    pd_free = _csv_columns(series)
    return Simulation(text, pd_free)


def _csv_columns(text: str) -> Dict[str, list]:
    """The columns of a numeric CSV text, by header name."""
    lines = [l for l in io.StringIO(text).read().splitlines() if l]
    header = lines[0].split(",")
    cols: Dict[str, list] = {h: [] for h in header}
    for line in lines[1:]:
        for h, cell in zip(header, line.split(",")):
            try:
                cols[h].append(float(cell))
            except ValueError:
                cols[h].append(cell)
    return cols


def batch(
    manifest: PathLike,
    out: PathLike,
    *,
    model: Optional[str] = None,
    effects: Optional[Union[str, Sequence[str]]] = None,
    seed: Optional[int] = None,
    jobs: Optional[int] = None,
    resume: Optional[bool] = None,
    force: Optional[bool] = None,
    progress: Progress = False,
    **options: Any,
) -> Batch:
    """Fits a squad (``takeoff batch``): every jump of ``manifest`` (a CSV:
    trial, file, and optionally mass_kg, vx_m_s, vy_m_s, leg_length_m,
    angle_of_attack_deg) in parallel into the folder ``out``, one result per
    jump, with ``summary.csv`` and ``summary.json``. ``resume=True`` keeps
    results of an interrupted run whose inputs are unchanged; ``force=True``
    refits everything; ``jobs`` jumps at a time (default one per core). The
    other options are :func:`fit`'s. Ctrl-C stops it; the jumps written stay.

    Returns a :class:`Batch`: ``.to_dataframe()`` (one row per jump).

    Example::

        >>> b = takeoff.batch("fixtures/squad/manifest.csv", "fits", model="two-mass")
        >>> takeoff.table1("fits").to_dataframe()
    """
    opts = _clean(dict(options, model=model, effects=effects, seed=seed, jobs=jobs, resume=resume, force=force))
    text = _native.batch(os.fspath(manifest), os.fspath(out), opts, _progress(progress))
    _end_progress(progress)
    return Batch(text, os.fspath(out))


def table1(folder: PathLike) -> Table1:
    """The squad's fits in ``folder`` (a :func:`batch` folder) beside the
    paper's Table 1 (``takeoff table1``): each parameter's mean and SD over
    the jumps that determine it, beside the paper's.

    Example::

        >>> takeoff.table1("fits").to_dataframe()
    """
    return Table1(_native.table1(os.fspath(folder)))


def c3d_plates(path: PathLike) -> Dict[str, Any]:
    """What a C3D file holds (``takeoff convert FILE --list``): the processor
    format, the rates, the frames (and any missing at the end), and every
    force plate: its type (1-4), corners in the lab (m), channels and the
    load it carries. Use it to choose ``plate=`` for :func:`read_trial`.

    Example::

        >>> info = takeoff.c3d_plates("trial.c3d")
        >>> [(p["number"], p["plate_type"], p["load"]) for p in info["plates"]]
    """
    return json.loads(_native.c3d_list(os.fspath(path)))


def convert(
    path: PathLike,
    out: PathLike,
    *,
    plate: Optional[int] = None,
    travel: Optional[str] = None,
    force: bool = False,
):
    """Writes one force plate of a C3D file as takeoff reads it
    (``takeoff convert FILE --plate N --out FILE.csv``): every analog sample
    from the first, ``time_s`` (s), ``fx_N`` along the direction of travel,
    ``fy_N`` vertical up, ``fz_N`` lateral (N, force on the athlete) and the
    centre of pressure (m). ``plate`` counts from 1 (default: the plate with
    the take-off); ``travel`` is the direction of travel as a lab axis
    (``"+y"``); ``force=True`` replaces an existing ``out``.

    Returns the CSV as a pandas DataFrame; its summary (plate, type,
    contact, warnings) is in ``.attrs["conversion"]``.
    """
    import pandas as pd

    summary = json.loads(
        _native.c3d_convert(os.fspath(path), os.fspath(out), plate, travel, force)
    )
    frame = pd.read_csv(os.fspath(out))
    frame.attrs["conversion"] = summary
    return frame


def load(path: PathLike) -> Document:
    """Reads a result document the command line wrote (``--out``): a fit, a
    diagnosis, a ladder, a batch summary or a Table 1, as its class."""
    with open(os.fspath(path), encoding="utf-8") as f:
        text = f.read()
    kind = json.loads(text).get("kind", "")
    cls = {
        "fit": FitResult,
        "diagnosis": Diagnosis,
        "ladder": Ladder,
        "batch": Batch,
        "table1": Table1,
    }.get(kind, Document)
    return cls(text)


def _end_progress(progress: Progress) -> None:
    if progress is True:
        sys.stderr.write("\r\x1b[K")
        sys.stderr.flush()
