"""Training recipes by name: a DDPG preset (with overrides), the task options and, for
``seed``, its own budget; or an SB3 algorithm as an outside anchor. ``zenbots train
--recipe``, ``zenbots table2`` and ``zenbots time-to-success`` read them.
"""

from __future__ import annotations

# A recipe: an agent preset (with overrides) and the task options, or an SB3 algorithm.
# tuned's task options (supervisor_env.tasks.navigation): progress reward with a time cost,
# forward-only drive, the clearance term (weight 0.4) on the body's true gap to the nearest
# obstacle (privileged, as the supervisor's reward may be), IR values linearised in
# distance, and the last 3 observation frames; the "tuned" preset has TD3's fixes,
# LayerNorm critics and 3-step returns (agents/presets.py).
TUNED_ENV = {"reward": "progress_time", "reverse": False, "clearance": 0.4,
             "clearance_from": "body", "ir_obs": "linear", "history": 3}
NO_TD3 = {"twin_critics": False, "target_noise": 0.0, "policy_delay": 1}
# the memory recipes' observation (world map_nav_mixed_sweep): the stall count, the ToF and
# the sweep memory's free travel ahead, each shielded as its recipe says
SWEEP_ENV = {**TUNED_ENV, "stall_obs": 300, "tof_obs": True, "sweep_obs": True}
SMOOTH = 0.1  # the smoothness term's weight in every "+smooth" recipe
# seed's task options and budget, from the find-and-avoid code where the report is silent
# (agents/presets.py, docs/results/seed_recipe.md): its 0.12 m target threshold, its drive
# (forward-only gas of 0-4 rad/s), its observation scaling, and its 499-episode loop of
# episodes of at most 600 steps (the registered env's limit). The report's reward is a
# per-step case table (-10 while in collision, +500 at the target, else -d); a collision
# does not end the episode, or crashing at -10 would beat every episode that does not
# find the target (the "seed-collision_ends" ablation). A recipe's "train" is its budget:
# it replaces --steps.
SEED_ENV = {"threshold": 0.12, "drive": "find_and_avoid", "ir_obs": "find_and_avoid",
            "target_obs": "find_and_avoid", "terminate_on_collision": False}
SEED_TRAIN = {"total_episodes": 499, "total_steps": 499 * 600}
# seed's task with tuned's reward: its progress, its clearance cost, a crash ending the episode
TUNED_DRIVE = {"drive": "gas_wheel", "reverse": False}  # tuned's drive (the default gas_wheel)
SEED_TUNED_REWARD = {**SEED_ENV, **{k: TUNED_ENV[k] for k in ("reward", "clearance",
                                                            "clearance_from")},
                     "terminate_on_collision": True}
# tuned+dr's sim-to-real effects (docs/sim-to-real.md): each reading 0-4 control steps
# late (2 +- 2, in order), a tenth of readings and commands lost, the IR tables' noise
# doubled, and per episode the floor's and wheels' friction, the mass, the wheels' radius
# and axle, each motor's and each IR sensor's gain drawn anew
DR_EFFECTS = {
    "latency": {"observation_steps": 2, "observation_jitter_steps": 2, "packet_loss": 0.1},
    "sensors": {"noise_scale": 2.0},
    "dynamics": {"floor_friction": [0.4, 1.6], "wheel_friction": [0.8, 1.2],
                 "mass": [0.8, 1.2], "wheel_radius": [-0.06, 0.06],
                 "axle_length": [-0.05, 0.05], "motor_gain": [0.95, 1.05],
                 "sensor_gain": [0.9, 1.1]}}
# tuned+dr_mild: closer to the nominal world (0-2 steps late, 5 % lost, IR noise x1.5),
# the same per-episode dynamics
DR_MILD_EFFECTS = {
    "latency": {"observation_steps": 1, "observation_jitter_steps": 1, "packet_loss": 0.05},
    "sensors": {"noise_scale": 1.5}, "dynamics": DR_EFFECTS["dynamics"]}
RECIPES: dict[str, dict] = {
    "seed": {"preset": "seed", "env": SEED_ENV, "train": SEED_TRAIN},
    # the report's text alone, ambiguities settled without its code (zenbots' first reading)
    "seed_literal": {"preset": "seed_literal", "env": {}},
    "tuned": {"preset": "tuned", "env": TUNED_ENV},
    # tuned, trained under domain randomisation (its evaluations too: the same world)
    "tuned+dr": {"preset": "tuned", "env": {**TUNED_ENV, "effects": DR_EFFECTS}},
    "tuned+dr_mild": {"preset": "tuned", "env": {**TUNED_ENV, "effects": DR_MILD_EFFECTS}},
    "sb3_td3": {"sb3": "TD3", "env": TUNED_ENV},
    # the lidar robot with its own SLAM (zenbots/SlamNavigation-v0, whose defaults are
    # tuned's task options): the map's potential shapes the reward, or does not
    "slam": {"preset": "tuned", "env": {"slam_shaping": 1.0}},
    "slam-shaping": {"preset": "tuned", "env": {"slam_shaping": 0.0}},
    # the map's detour added to the true straight line (slam_potential="detour"), so an
    # offset between the SLAM frame and the world does not move the goal near the target
    "slam_detour": {"preset": "tuned", "env": {"slam_shaping": 1.0,
                                               "slam_potential": "detour"}},
    # slam_detour with the smoothness cost (0.1 |a_t - a_(t-1)|_1 / 2 a step, the last
    # action observed): against the stop beside the target, turning left and right in turn
    "slam_detour+smooth": {"preset": "tuned", "env": {"slam_shaping": 1.0,
                                                      "slam_potential": "detour",
                                                      "smooth": SMOOTH}},
    # slam with a crash costing 100 instead of 10: about the progress a detour risks
    "slam+collision_cost": {"preset": "tuned", "env": {"slam_shaping": 1.0,
                                                       "collision_cost": 100.0}},
    # the same two, observing the map's way to the goal (its length and the bearing of
    # its waypoint, from the SLAM pose) instead of the simulator's straight line
    "slam+path_obs": {"preset": "tuned", "env": {"slam_shaping": 1.0,
                                                 "slam_observation": "path"}},
    "slam-shaping+path_obs": {"preset": "tuned", "env": {"slam_shaping": 0.0,
                                                         "slam_observation": "path"}},
    # the e-puck with its own map (zenbots/EpuckMapping-v0, world map_nav_mixed): tuned's
    # task options, the way to the target from its IR map and wheel odometry
    # (supervisor_env/tasks/mapping_navigation.py), progress along the true shortest path
    "tuned+map": {"preset": "tuned", "env": TUNED_ENV},
    # tuned+map with a step costing 0.05 instead of 0.01: a policy that freezes or circles
    # at a gap's mouth pays 50 over an episode, five crashes' worth, not 10 (an ablation:
    # it stalls less and crashes more, docs/results/generalisation.md)
    "tuned+map+hurry": {"preset": "tuned", "env": {**TUNED_ENV, "time_penalty": 0.05}},
    # tuned+map observing the steps since its way to the goal last got shorter (300 fill
    # it: the failure window's 9.6 s), so a policy stalled at a gap's mouth sees its
    # observation change and need not repeat its action
    "tuned+map+stall": {"preset": "tuned", "env": {**TUNED_ENV, "stall_obs": 300}},
    # tuned+map+stall whose policy acts as a residual on a hand-written route follower
    # (supervisor_env/residual.py: towards the map's way, away from near IR readings), so
    # training starts from the follower's behaviour instead of from random driving
    "tuned+map+stall+follow": {"preset": "tuned", "env": {**TUNED_ENV, "stall_obs": 300,
                                                          "prior": "follow"}},
    # tuned+map+stall behind the IR shield (supervisor_env/shield.py): the forward gas capped
    # as the IR sensors near an obstacle (a stop at 3.5 cm ahead), so that a crash needs
    # the policy to turn into what it sees
    "tuned+map+stall+shield": {"preset": "tuned", "env": {**TUNED_ENV, "stall_obs": 300,
                                                          "shield": "ir"}},
    # the same observing the e-puck2's time-of-flight reading ahead and shielded by it too
    # (world map_nav_mixed_tof_obs: a stop 2 cm short of what its beam sees dead ahead,
    # between the front IR beams)
    "tuned+map+stall+tof_shield": {"preset": "tuned", "env": {
        **TUNED_ENV, "stall_obs": 300, "tof_obs": True, "shield": "ir+tof"}},
    # the same also observing and shielded by the body's free travel ahead against the
    # hits its sensors saw in the last 90 steps (world map_nav_mixed_sweep): a wall's end
    # that slips between the +-46 and +-90 degree beams is still remembered
    "tuned+map+stall+sweep_shield": {"preset": "tuned", "env": {**SWEEP_ENV,
                                                                "shield": "ir+tof+sweep"}},
    # the same trained behind cruise+ir+tof+sweep: full forward gas where the robot's own
    # sensors see the way clear, so the policy learns the drive it is played with
    "tuned+map+stall+sweep_cruise": {"preset": "tuned", "env": {
        **SWEEP_ENV, "shield": "cruise+ir+tof+sweep"}},
    # the same with the smoothness term (tuned+smooth's): a turn taken back costs, and
    # the last action is observed; in the maze a fifth of the steps go to turning
    "tuned+map+stall+sweep_cruise+smooth": {"preset": "tuned", "env": {
        **SWEEP_ENV, "shield": "cruise+ir+tof+sweep", "smooth": SMOOTH}},
    # ablations of tuned: "tuned-X" has ingredient X removed, "tuned+X" has X added
    "tuned-history": {"preset": "tuned", "env": {**TUNED_ENV, "history": 1}},
    "tuned-n_step": {"preset": "tuned", "env": TUNED_ENV, "overrides": {"n_step": 1}},
    "tuned-body_clearance": {"preset": "tuned", "env": {**TUNED_ENV, "clearance_from": "ir"}},
    "tuned-clearance": {"preset": "tuned", "env": {**TUNED_ENV, "clearance": 0.0}},
    "tuned-td3": {"preset": "tuned", "env": TUNED_ENV, "overrides": NO_TD3},
    "tuned-layer_norm": {"preset": "tuned", "env": TUNED_ENV,
                         "overrides": {"critic_layer_norm": False}},
    "tuned-forward_only": {"preset": "tuned", "env": {**TUNED_ENV, "reverse": True}},
    "tuned-linear_ir": {"preset": "tuned", "env": {**TUNED_ENV, "ir_obs": "raw"}},
    "tuned-progress": {"preset": "tuned", "env": {**TUNED_ENV, "reward": "seed"}},
    "tuned+obs_norm": {"preset": "tuned", "env": TUNED_ENV, "overrides": {"obs_norm": True}},
    "tuned+smooth": {"preset": "tuned", "env": {**TUNED_ENV, "smooth": SMOOTH}},
    # SB3 TD3's settings where they differ from tuned's, one at a time
    "tuned+sb3_noise": {"preset": "tuned", "env": TUNED_ENV,
                        "overrides": {"gaussian_sigma": 0.1}},
    "tuned+sb3_batch": {"preset": "tuned", "env": TUNED_ENV, "overrides": {"batch_size": 256}},
    # fewer random steps before the first update (tuned's: 5,000)
    "tuned+warmup2000": {"preset": "tuned", "env": TUNED_ENV,
                         "overrides": {"warmup_steps": 2_000}},
    "tuned+warmup1000": {"preset": "tuned", "env": TUNED_ENV,
                         "overrides": {"warmup_steps": 1_000}},
    # ablations of seed: the find-and-avoid code's actor-target bug, and its differences
    # from seed_literal one at a time
    "seed+frozen_actor_target": {"preset": "seed", "env": SEED_ENV, "train": SEED_TRAIN,
                                 "overrides": {"freeze_actor_target": True}},
    "seed-collision_ends": {"preset": "seed", "env": {**SEED_ENV, "terminate_on_collision": True},
                            "train": SEED_TRAIN},
    "seed-threshold": {"preset": "seed", "env": {**SEED_ENV, "threshold": 0.05},
                       "train": SEED_TRAIN},
    "seed-ou_dt": {"preset": "seed", "env": SEED_ENV, "train": SEED_TRAIN,
                   "overrides": {"ou_dt": 1.0}},
    "seed-drive": {"preset": "seed", "env": {**SEED_ENV, "drive": "gas_wheel"},
                   "train": SEED_TRAIN},
    "seed-networks": {"preset": "seed", "env": SEED_ENV, "train": SEED_TRAIN,
                      "overrides": {"networks": "mlp", "actor_output": "sigmoid",
                                    "critic_optimizer": "adam"}},
    # the one ingredient of tuned that seed lacks most: the progress reward (100 per metre
    # gained, +10 at the target) in place of the report's -d per step and +500
    "seed+progress": {"preset": "seed", "env": {**SEED_ENV, "reward": "progress_time"},
                      "train": SEED_TRAIN},
    # row 3 (the box on the straight line to the target), from seed+progress towards tuned:
    # tuned's whole reward (its clearance cost, and a collision ending the episode) on the
    # report's learner; and tuned's learner on seed+progress's task
    "seed+tuned_reward": {"preset": "seed", "env": SEED_TUNED_REWARD, "train": SEED_TRAIN},
    "seed+progress+tuned_agent": {"preset": "tuned",
                                  "env": {**SEED_ENV, "reward": "progress_time"},
                                  "train": SEED_TRAIN},
    # both (seed's drive, observation and threshold left); and tuned's whole task on the
    # report's learner
    "seed+tuned_reward+tuned_agent": {"preset": "tuned", "env": SEED_TUNED_REWARD,
                                      "train": SEED_TRAIN},
    "seed+tuned_task": {"preset": "seed", "env": TUNED_ENV, "train": SEED_TRAIN},
    # tuned's drive (gas and wheel, forward only) alone, with the report's reward; then
    # seed+tuned_reward with tuned's observation (IR linear in distance, its target
    # encoding, 3 frames), or with tuned's drive
    "seed+tuned_drive": {"preset": "seed", "env": {**SEED_ENV, **TUNED_DRIVE},
                         "train": SEED_TRAIN},
    "seed+tuned_reward+tuned_obs": {"preset": "seed", "env": {
        **SEED_TUNED_REWARD, "ir_obs": "linear", "target_obs": "zenbots", "history": 3},
        "train": SEED_TRAIN},
    "seed+tuned_reward+tuned_drive": {"preset": "seed", "env": {
        **SEED_TUNED_REWARD, **TUNED_DRIVE}, "train": SEED_TRAIN},
    # seed+tuned_reward with 1,000-step episodes: whether the code's drive (at most 4 rad/s)
    # fails row 3 for want of time
    "seed+tuned_reward+long_episodes": {"preset": "seed", "env": {
        **SEED_TUNED_REWARD, "max_episode_steps": 1000}, "train": SEED_TRAIN},
    # seed+tuned_reward with the actor's sigmoid rescaled onto [-1, 1]: the code's drive,
    # but a policy that can turn both ways and stop (the unscaled sigmoid only turns right
    # and never drops below 2 rad/s of gas)
    "seed+tuned_reward-unscaled_actions": {"preset": "seed", "env": SEED_TUNED_REWARD,
                                           "train": SEED_TRAIN,
                                           "overrides": {"actor_output": "sigmoid"}},
    "seed-unscaled_actions": {"preset": "seed", "env": SEED_ENV, "train": SEED_TRAIN,
                              "overrides": {"actor_output": "sigmoid"}},
}
