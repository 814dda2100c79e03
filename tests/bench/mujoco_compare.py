"""MuJoCo's cost per step on the model `evoswim mjcf` exported, beside evoswim's
own `bench` figures for the same creature; prints one JSON object.

Each evaluation is 500 steps of the model's own time step (the size of evoswim's
mean physics step; `mujoco-compare.sh` exports it so) from a fresh state; the actuators follow a sine so the joints move.
Two MuJoCo figures: a Python loop of `mj_step` that sets the controls each step
(what a Python user pays), and `mujoco.rollout`, which takes the same controls
and steps in C with no Python in the loop (MuJoCo's own cost). The ratio is
against the second, the stricter one.
"""
import json
import math
import sys
import time

import mujoco
import numpy as np


def main() -> None:
    xml, evals, ours = sys.argv[1], int(sys.argv[2]), json.loads(sys.argv[3])
    model = mujoco.MjModel.from_xml_path(xml)
    data = mujoco.MjData(model)
    lo, hi = model.actuator_ctrlrange[:, 0], model.actuator_ctrlrange[:, 1]

    def evaluation() -> None:
        mujoco.mj_resetData(model, data)
        for k in range(500):
            s = math.sin(2 * math.pi * k * model.opt.timestep / 0.8)
            data.ctrl[:] = lo + (hi - lo) * (0.5 + 0.5 * s)
            mujoco.mj_step(model, data)

    evaluation()  # warm up
    start = time.perf_counter()
    for _ in range(evals):
        evaluation()
    seconds = time.perf_counter() - start
    mj_python = seconds * 1e6 / (evals * 500)

    # The same evaluations through rollout: all 500 steps in C.
    from mujoco import rollout
    mujoco.mj_resetData(model, data)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.zeros((1, mujoco.mj_stateSize(model, spec)))
    mujoco.mj_getState(model, data, state[0], spec)
    ks = np.arange(500)
    wave = 0.5 + 0.5 * np.sin(2 * np.pi * ks * model.opt.timestep / 0.8)
    control = (lo + (hi - lo) * wave[:, None])[None, :, :]
    rollout.rollout(model, data, state, control)  # warm up
    start = time.perf_counter()
    for _ in range(evals):
        rollout.rollout(model, data, state, control)
    mj = (time.perf_counter() - start) * 1e6 / (evals * 500)
    print(json.dumps({
        "creature_bodies": model.nbody - 1,
        "dofs": model.nu,
        "timestep": model.opt.timestep,
        "mujoco_version": mujoco.__version__,
        "mujoco_micros_per_step_python_loop": mj_python,
        "mujoco_micros_per_step": mj,
        "evoswim_micros_per_physics_step": ours["micros_per_physics_step"],
        "evoswim_substeps": ours["substeps"],
        "ratio_evoswim_over_mujoco": ours["micros_per_physics_step"] / mj,
        # A step of 0.05 s: ours as it is; MuJoCo's as that many of its steps.
        "evoswim_micros_per_step": ours["micros_per_step"],
        "mujoco_micros_per_step_of_dt": mj * round(0.05 / model.opt.timestep),
        "finite": bool(all(math.isfinite(x) for x in data.qpos)),
    }, indent=2))


if __name__ == "__main__":
    main()
