"""The Python package against the command line: the same documents, the same
messages, the same numbers (the demo trial's known truth), and the Python
side's own promises (DataFrames, arrays in, Ctrl-C, the GIL released)."""

import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import takeoff

ROOT = Path(__file__).resolve().parents[2]
DEMO = ROOT / "fixtures" / "trials" / "demo.csv"


def cli():
    """The takeoff binary the workspace built (`cargo build --release`)."""
    exe = os.environ.get("TAKEOFF_BIN") or str(ROOT / "target" / "release" / "takeoff")
    if not os.path.exists(exe):
        pytest.skip(f"no takeoff binary at {exe}: run `cargo build --release` first")
    return exe


def run_cli(*args, cwd=ROOT):
    return subprocess.run([cli(), "-q", *args], cwd=cwd, capture_output=True, text=True)


def test_a_fit_is_the_command_lines_document_byte_for_byte(tmp_path):
    # Source: the contract of issue 16: the same seed gives the same document.
    out = tmp_path / "fit.json"
    r = run_cli("fit", "fixtures/trials/demo.csv", "--bootstrap", "50", "--seed", "3", "--out", str(out))
    assert r.returncode == 0, r.stderr
    os.chdir(ROOT)
    py = takeoff.fit("fixtures/trials/demo.csv", bootstrap=50, seed=3)
    assert py.json == out.read_text()
    assert py.kind == "fit"


def test_arrays_give_the_same_document_as_the_file(tmp_path):
    # Source: the demo CSV's own columns and sidecar, named as the file.
    os.chdir(ROOT)
    data = pd.read_csv(DEMO)
    meta = json.loads((DEMO.with_suffix(".json")).read_text())
    vx, vy = meta.pop("touchdown_velocity_m_s")
    trial = takeoff.Trial.from_arrays(
        data["time_s"].to_numpy(),
        data["fx_N"].to_numpy(),
        data["fy_N"].to_numpy(),
        mass_kg=meta.pop("mass_kg"),
        vx_m_s=vx,
        vy_m_s=vy,
        leg_length_m=meta.pop("leg_length_m"),
        angle_of_attack_deg=meta.pop("angle_of_attack_deg"),
        name="fixtures/trials/demo.csv",
        sidecar=meta,
    )
    from_file = takeoff.fit("fixtures/trials/demo.csv", bootstrap=0)
    from_arrays = takeoff.fit(trial, bootstrap=0)
    assert from_arrays.json == from_file.json


def test_the_demo_fit_recovers_its_truth():
    # Source: fixtures/trials/demo.truth.csv (the demo was made with these),
    # and the noise floor of the demo's 1 kHz record: the fit reaches it.
    os.chdir(ROOT)
    truth = pd.read_csv(ROOT / "fixtures" / "trials" / "demo.truth.csv")
    row = dict(zip(truth.columns, truth.iloc[0]))
    r = takeoff.fit("fixtures/trials/demo.csv", bootstrap=0)
    df = r.to_dataframe()
    assert df.loc["k", "unit"] == "N/m"
    assert abs(df.loc["k", "value"] - float(row["k"])) / float(row["k"]) < 0.15
    assert r.rmse_N < 5.0, r.rmse_N  # the demo's noise is 3.7 N
    assert set(["value", "unit", "ci95_low", "ci95_high", "identifiability", "reason"]) <= set(df.columns)


def test_curves_hold_measured_model_and_residual_in_N_and_BW():
    os.chdir(ROOT)
    r = takeoff.fit("fixtures/trials/demo.csv", bootstrap=0)
    c = r.curves()
    for col in ["time_s", "fx_measured_N", "fy_model_N", "fx_residual_N", "fy_residual_bw"]:
        assert col in c.columns, col
    # Residual = model - measured, and BW = N / (m g) with g = 9.80665 m/s^2.
    assert np.allclose(c["fy_residual_N"], c["fy_model_N"] - c["fy_measured_N"])
    bw = 73.5 * 9.80665
    assert np.allclose(c["fy_measured_bw"] * bw, c["fy_measured_N"])
    # The RMSE of the curves is the document's RMSE.
    rmse = np.sqrt(np.mean(np.concatenate([c["fx_residual_N"], c["fy_residual_N"]]) ** 2))
    assert abs(rmse - r.rmse_N) < 1e-6 * r.rmse_N


def test_an_error_carries_the_command_lines_message(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time_s,fx_N,fy_N\n0,1,2\n0.001,nan,3\n")
    r = run_cli("fit", str(bad))
    assert r.returncode == 2
    with pytest.raises(takeoff.BadInput) as e:
        takeoff.fit(bad)
    first = r.stderr.splitlines()[0]
    assert first.startswith("error: ")
    assert str(e.value).splitlines()[0] == first[len("error: "):]
    assert isinstance(e.value, ValueError)


def test_an_unknown_keyword_is_refused_by_name():
    with pytest.raises(TypeError, match="unexpected keyword argument populatoin"):
        takeoff.fit(DEMO, populatoin=4)
    with pytest.raises(TypeError, match="weights"):
        takeoff.fit(DEMO, weights="1,2,3")


def test_weights_change_the_fit():
    # Source: the Fx residual weighted 10x must fit Fx better than equal weights.
    os.chdir(ROOT)
    even = takeoff.fit("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0)
    fx = takeoff.fit("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0, weights=(10, 1))
    assert fx.document["rmse_fx_N"] < even.document["rmse_fx_N"]
    assert fx.document["settings"] != even.document["settings"]


def test_simulate_at_the_paper_means_matches_the_command_line():
    r = run_cli("simulate", "--model", "two-mass", "--json")
    assert r.returncode == 0, r.stderr
    cli_doc = json.loads(r.stdout)
    s = takeoff.simulate("two-mass")
    assert s.summary["x_jump_m"] == cli_doc["x_jump_m"]
    # The paper's finding: about 5.8 m at its means (docs/physics.md: 5.836 m).
    assert 5.7 < s.summary["x_jump_m"] < 6.0
    assert isinstance(s.series["fy_N"], np.ndarray)
    # Impulse = momentum change: the vertical impulse of the GRF minus the
    # weight's equals m (vy_takeoff - vy_touchdown), to the step's accuracy.
    t, fy = s.series["time_s"], s.series["fy_N"]
    m = s.document["parameters"]["mass_kg"]["value"]
    vy0 = s.document["parameters"]["vy_m_s"]["value"]
    impulse = np.trapezoid(fy - m * 9.80665, t) if hasattr(np, "trapezoid") else np.trapz(fy - m * 9.80665, t)
    vy1 = s.summary["takeoff_velocity_m_s"][1]
    assert abs(impulse - m * (vy1 - vy0)) < 0.02 * m * abs(vy1 - vy0)


def test_a_changed_stiffness_changes_the_jump():
    soft = takeoff.simulate("spring-mass", k=8000)
    stiff = takeoff.simulate("spring-mass", k=30000)
    assert soft.summary["dr_max_m"] > stiff.summary["dr_max_m"]


def test_the_papers_take_off_criterion_is_a_keyword():
    # Source: docs/physics.md section 2.6: with a swing mass the ground lets go
    # after the leg force returns to zero; the CLI's --take-off leg-force.
    r = run_cli("simulate", "--model", "two-mass", "--take-off", "leg-force", "--json")
    assert r.returncode == 0, r.stderr
    cli_doc = json.loads(r.stdout)
    paper = takeoff.simulate("two-mass", take_off="leg-force")
    ground = takeoff.simulate("two-mass")
    assert paper.document["take_off"] == "leg-force"
    assert ground.document["take_off"] == "ground-force"
    assert paper.summary["contact_time_s"] == cli_doc["contact_time_s"]
    dt = ground.summary["contact_time_s"] - paper.summary["contact_time_s"]
    assert abs(dt - 1.46e-3) < 0.02e-3
    with pytest.raises(ValueError, match="leg-force"):
        takeoff.simulate("two-mass", take_off="paper")


def test_simulate_from_a_fit_reproduces_its_model_curve():
    os.chdir(ROOT)
    r = takeoff.fit("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0)
    s = takeoff.simulate(from_result=r)
    assert s.document["model"] == "spring-mass"
    assert s.document["parameters"]["k"]["value"] == r.parameters["k"]


def test_diagnose_names_the_swing_mass_on_the_demo():
    # Source: the demo was made with the two-mass model: spring-mass lacks
    # the swing mass (docs/guide.md section 3).
    os.chdir(ROOT)
    d = takeoff.diagnose("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0)
    assert d.verdict.startswith("swing-mass is missing"), d.verdict
    cands = d.candidates()
    assert cands.iloc[0]["effect"] == "swing-mass"
    assert "phase" in d.phases().columns


def test_the_paper_ladder_falls_to_the_noise():
    os.chdir(ROOT)
    lad = takeoff.ladder("fixtures/trials/demo.csv", paper=True, bootstrap=0)
    df = lad.to_dataframe()
    assert list(df["model"])[-1] == "two-mass"
    rmse = list(df["rmse_N"])
    assert rmse[0] > 10 * rmse[-1], rmse
    c = lad.curves()
    assert sorted(c["rung"].unique()) == list(range(len(df)))


def test_batch_and_table1(tmp_path):
    squad = ROOT / "fixtures" / "squad"
    lines = (squad / "manifest.csv").read_text().splitlines()
    manifest = tmp_path / "manifest.csv"
    rows = [lines[0]]
    for line in lines[1:4]:
        name, file, *rest = line.split(",")
        rows.append(",".join([name, str(squad / file), *rest]))
    manifest.write_text("\n".join(rows) + "\n")
    events = []
    b = takeoff.batch(manifest, tmp_path / "fits", bootstrap=0, progress=events.append)
    assert [j["status"] for j in b.jumps] == ["fitted"] * 3
    assert any(e.get("stage") == "jump" for e in events)
    df = b.to_dataframe()
    assert list(df.index) == ["jump01", "jump02", "jump03"]
    t = takeoff.table1(tmp_path / "fits").to_dataframe()
    assert t.loc["k", "unit"] == "kN/m"
    assert t.loc["k", "paper_model.mean"] == 14.6  # the paper's Table 1
    assert t.loc["k", "squad_model.n"] == 3


def test_progress_reaches_a_callable():
    os.chdir(ROOT)
    events = []
    takeoff.fit("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0, progress=events.append)
    stages = {e["stage"] for e in events}
    assert "ga" in stages and "refinement" in stages, stages


def test_ctrl_c_stops_a_long_fit():
    os.chdir(ROOT)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.time()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        # 2000 generations of 400: minutes, were it not stopped.
        takeoff.fit("fixtures/trials/demo.csv", population=400, generations=2000, bootstrap=0)
    assert time.time() - t0 < 10


def test_the_gil_is_released_during_a_fit():
    os.chdir(ROOT)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    try:
        takeoff.fit("fixtures/trials/demo.csv", bootstrap=0)
    finally:
        done.set()
        th.join()
    # A fit of the demo takes about 0.5 s: with the GIL held the counter
    # could not run at all.
    assert len(ticks) > 50, len(ticks)


def test_a_saved_document_loads_back(tmp_path):
    os.chdir(ROOT)
    r = takeoff.fit("fixtures/trials/demo.csv", bootstrap=0)
    r.save(tmp_path / "fit.json")
    back = takeoff.load(tmp_path / "fit.json")
    assert isinstance(back, takeoff.FitResult)
    assert back.rmse_N == r.rmse_N
    with pytest.raises(ValueError, match="no curves"):
        back.curves()


def test_help_shows_an_example_and_units():
    doc = takeoff.fit.__doc__
    assert "Example" in doc and "N/m" in doc
    assert "m/s" in takeoff.Trial.from_arrays.__doc__


def test_a_c3d_file_lists_its_plates_and_converts_as_the_command_line_does(tmp_path):
    # Source: fixtures/twin/swing-mass.c3d holds the forces of
    # fixtures/hidden/swing-mass.csv on one TYPE-2 plate (its generator).
    c3d = ROOT / "fixtures" / "twin" / "swing-mass.c3d"
    info = takeoff.c3d_plates(c3d)
    assert [p["plate_type"] for p in info["plates"]] == [2]
    assert info["plates"][0]["load"] == "carries"
    df = takeoff.convert(c3d, tmp_path / "py.csv", plate=1)
    r = run_cli("convert", str(c3d), "--plate", "1", "--out", str(tmp_path / "cli.csv"))
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "cli.csv").read_bytes()
    assert list(df.columns[:4]) == ["time_s", "fx_N", "fy_N", "fz_N"]
    trial = takeoff.read_trial(c3d)
    assert abs(trial.contact["contact_time_s"] - (df.attrs["conversion"]["contact_s"][1] - df.attrs["conversion"]["contact_s"][0])) < 1e-9
    with pytest.raises(takeoff.BadInput, match="--plate 2|plate 2"):
        takeoff.convert(c3d, tmp_path / "x.csv", plate=2)


def test_curves_are_the_command_lines_curves_byte_for_byte(tmp_path):
    out = tmp_path / "curves.csv"
    r = run_cli("diagnose", "fixtures/trials/demo.csv", "--model", "spring-mass", "--bootstrap", "0", "--curves", str(out), "--json")
    assert r.returncode == 0, r.stderr
    os.chdir(ROOT)
    d = takeoff.diagnose("fixtures/trials/demo.csv", model="spring-mass", bootstrap=0)
    assert d.curves_csv == out.read_text()
    assert json.loads(r.stdout)["verdict"] == d.verdict
