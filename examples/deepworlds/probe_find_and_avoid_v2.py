"""Builds deepworlds' FindAndAvoidV2RobotSupervisor with its trainer's settings (sonars
of 4 rays, 2.5 % noise) and plays random masked actions on three of its map kinds: its
scene tree, sensors and procedural maps under zenbots. A probe, not training (its
trainer needs gym's API, below). Copy it beside deepworlds' robot_supervisor_manager.py
in a run folder of run.sh, and name it as the world's controller:

    sed -i 's|robot_supervisor_manager.py|probe_find_and_avoid_v2.py|' world.toml
    zenbots run world.toml
"""
import numpy as np
from find_and_avoid_v2_robot_supervisor import FindAndAvoidV2RobotSupervisor

env = FindAndAvoidV2RobotSupervisor("probe", 16384, step_window=1, seconds_window=1,
                                    add_action_to_obs=True, max_ds_range=100,
                                    reset_on_collisions=4096, manual_control=False,
                                    on_target_threshold=0.1, ds_type="sonar", ds_n_rays=4,
                                    ds_aperture=0.1, ds_resolution=-1.0, ds_noise=0.025,
                                    ds_denial_list=[])
rng = np.random.default_rng(0)
MAPS = (("diff_0", "random", 10), ("diff_2", "corridor", 4), ("diff_5", "random", 25))
for diff, kind, n in MAPS:
    env.set_difficulty({"type": kind, "number_of_obstacles": n, "min_target_dist": 3,
                        "max_target_dist": 5, "total_timesteps": 1}, diff)
    obs = env.reset()
    for _ in range(300):
        mask = np.array(env.get_action_mask())
        action = rng.choice(np.flatnonzero(mask)) if mask.any() else 0
        obs, reward, done, info = env.step(action)
        if done:
            obs = env.reset()
    ds = [round(v, 1) for v in env.current_dist_sensors]
    print(diff, "obs", len(obs), "distance sensors", ds[:5], "reached", env.reach_target_count,
          "collisions", env.collision_termination_count, flush=True)
