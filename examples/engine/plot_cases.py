"""The two "simulation cases" of Fleury et al. (digest part 1, paper 2), qualitatively:

    .venv/bin/python examples/engine/plot_cases.py [output folder, default build/engine]

Case 1: torque tracking (the dynamometer's PID holds the load-cell torque on T_ref: 325 N m,
a +100 N m ramp over 10-20 s), throttle 68 -> 80 deg at 28 s. Case 2: speed tracking
(n_ref ramps 2100 -> 2400 rpm over 5-25 s), a 10 deg throttle step at 10 s; the paper's
GPC fuel controller is replaced by the ideal mixer (README.md)."""
from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dynco.compiler import simulate  # noqa: E402

HERE = Path(__file__).resolve().parent
MODEL = HERE / "engine.yaml"
CASES = {
    "case1_torque_tracking": dict(stop_time=40.0, params={}),
    "case2_speed_tracking": dict(stop_time=30.0, params={
        "mode": 0, "t_r0": 5, "t_r1": 25, "t_a": 10, "da": math.radians(10), "w_e": 300}),
}
RPM = 30 / math.pi
CHOKED_KPA = 101.325 * (2 / 2.4) ** 3.5  # P0 (2/(k+1))^(k/(k-1)), k = 1.4


def main(out_dir: Path) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, case in CASES.items():
        res = simulate(MODEL, **case)
        fig, axes = plt.subplots(3, 2, sharex=True, figsize=(10, 7))
        (speed, torque), (pressure, level), (valve, lam) = axes
        speed.plot(res.time, res.w * RPM, label="speed")
        if case["params"].get("mode") == 0:
            speed.plot(res.time, res.w_ref * RPM, "k--", label="set point")
        speed.set_ylabel("speed [rpm]")
        torque.plot(res.time, res.engine_torque, label="engine (indicated - friction)")
        torque.plot(res.time, res.load_torque, label="load cell")
        if case["params"].get("mode", 1) == 1:
            torque.plot(res.time, res.T_ref, "k--", label="set point")
        torque.set_ylabel("torque [N m]")
        pressure.plot(res.time, res.P / 1e3)
        pressure.axhline(CHOKED_KPA, color="grey", ls=":", label="choked below")
        pressure.set_ylabel("manifold pressure [kPa]")
        level.plot(res.time, res.Dh * 1e3)
        level.set_ylabel("water layer [mm]")
        valve.plot(res.time, res.valve, label="outlet valve (PID output)")
        valve.plot(res.time, res["pid.I"], label="PID integral")
        valve.set_ylabel("[1]")
        lam.plot(res.time, res["lambda"], label="at the cylinders")
        lam.plot(res.time, res.lambda_sensor, label="sensor (delayed)")
        lam.set_ylabel("lambda [1]")
        for ax in axes.flat:
            ax.grid(True)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best", fontsize="small")
        for ax in axes[-1]:
            ax.set_xlabel("time [s]")
        fig.suptitle(f"Engine on a water-brake dynamometer: {name.replace('_', ' ')}")
        fig.tight_layout()
        fig.savefig(out_dir / f"{name}.png", dpi=100)
        print(out_dir / f"{name}.png")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("build/engine"))
