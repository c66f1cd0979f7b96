"""From a force-plate trial to a diagnosis figure, in the style of a notebook.

Run from the repository's root after ``pip install ./python matplotlib``:

    python python/examples/diagnose_a_trial.py [TRIAL] [--out FIGURE.png]

TRIAL defaults to the shipped demo (``fixtures/trials/demo.csv`` with its
sidecar JSON); a C3D works the same way (``read_trial(path, plate=2)``). The
figure shows the measured forces with the spring-mass model's over them, the
residual below, and the paper's ladder: how the error falls when the
missing effects are added. CI runs this script.
"""

# %% Imports: takeoff returns pandas DataFrames and numpy arrays.
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt

import takeoff

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("trial", nargs="?", default="fixtures/trials/demo.csv")
parser.add_argument("--out", default="diagnosis.png")
parser.add_argument("--seed", type=int, default=1)
args = parser.parse_args()

# %% Read the trial: the forces, the detected contact, the touch-down state.
trial = takeoff.read_trial(args.trial)
print(trial)
print("touch-down state:", trial.touchdown)
for w in trial.warnings:
    print(w)

# %% Diagnose the simplest model: where it fails and which effect is missing.
d = takeoff.diagnose(trial, model="spring-mass", seed=args.seed, bootstrap=0)
print(f"spring-mass RMSE {d.fit['rmse_N']:.1f} N")
print("verdict:", d.verdict)
print(d.candidates()[["effect", "delta_rmse_N", "delta_bic"]].head())

# %% The paper's ladder: spring-mass -> leg lengthening -> two-mass.
lad = takeoff.ladder(trial, paper=True, seed=args.seed, bootstrap=0)
rungs = lad.to_dataframe()
print(rungs[["model", "rmse_N"]])

# %% The figure: measured and model forces, the residual, the ladder.
curves = d.curves()
last = lad.curves()
last = last[last["rung"] == last["rung"].max()]
fig, (ax_f, ax_r, ax_l) = plt.subplots(
    3, 1, figsize=(7, 9), gridspec_kw={"height_ratios": [3, 1.4, 1.4]}
)
t_ms = curves["time_s"] * 1e3
ax_f.plot(t_ms, curves["fy_measured_bw"], color="0.3", lw=2, label="measured Fy")
ax_f.plot(t_ms, curves["fx_measured_bw"], color="0.6", lw=2, label="measured Fx")
ax_f.plot(t_ms, curves["fy_model_bw"], "C0--", label="spring-mass Fy")
ax_f.plot(t_ms, curves["fx_model_bw"], "C1--", label="spring-mass Fx")
ax_f.plot(last["time_s"] * 1e3, last["fy_model_bw"], "C2", lw=1, label=f"{rungs['model'].iloc[-1]} Fy")
ax_f.set_ylabel("force (body weights)")
ax_f.set_title(f"{os.path.basename(args.trial)}: {d.verdict.split(':')[0]}")
ax_f.legend(fontsize=8)
ax_r.plot(t_ms, curves["fy_residual_N"], "C0", label="Fy")
ax_r.plot(t_ms, curves["fx_residual_N"], "C1", label="Fx")
ax_r.axhline(0, color="0.5", lw=0.5)
ax_r.set_ylabel("model - measured (N)")
ax_r.set_xlabel("time from touch-down (ms)")
ax_r.legend(fontsize=8)
ax_l.bar(range(len(rungs)), rungs["rmse_N"], color="C2")
ax_l.set_xticks(range(len(rungs)), rungs["model"], fontsize=8)
ax_l.set_ylabel("RMSE (N)")
ax_l.set_yscale("log")
fig.tight_layout()
fig.savefig(args.out, dpi=110)
print("wrote", args.out)
