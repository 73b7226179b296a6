"""deepbots' ``TensorboardLogger``: logs actions, observations, rewards and episode scores
(with moving averages over ``windows``) of the env it wraps, with tensorboardX. The
verbosity levels are deepbots': ``v_action > 1``, ``v_observation > 1`` and ``v_reward > 1``
log every step, ``v_observation > 0`` and ``v_reward > 0`` every reset."""

from __future__ import annotations

import numpy as np


class TensorboardLogger:
    def __init__(self, controller, log_dir: str = "logs/results", v_action: int = 0,
                 v_observation: int = 0, v_reward: int = 0,
                 windows: tuple[int, ...] = (10, 100, 200)):
        from tensorboardX import SummaryWriter  # the [train] extra

        self.controller = controller
        self.v_action, self.v_observation, self.v_reward = v_action, v_observation, v_reward
        self.windows = list(windows)
        self.step_cntr = self.step_global = self.step_reset = 0
        self.score, self.score_history = 0.0, []
        self.file_writer = SummaryWriter(log_dir, flush_secs=30)

    def __getattr__(self, name: str):
        return getattr(self.__dict__["controller"], name)

    def step(self, action):
        observation, reward, done, info = self.controller.step(action)
        w, g = self.file_writer, self.step_global
        if self.v_action > 1:
            w.add_histogram("Actions/Per Global Step", np.asarray(action), global_step=g)
        if self.v_observation > 1:
            w.add_histogram("Observations/Per Global Step", np.asarray(observation),
                            global_step=g)
        if self.v_reward > 1:
            w.add_scalar("Rewards/Per Global Step", reward, g)
        if done:
            w.add_scalar("Is Done/Per Reset step", self.step_cntr, global_step=self.step_reset)
        self.score += reward
        self.step_cntr += 1
        self.step_global += 1
        return observation, reward, done, info

    def reset(self, **kw):
        observation = self.controller.reset(**kw)
        self.score_history.append(self.score)
        w, r = self.file_writer, self.step_reset
        if self.v_observation > 0:
            w.add_histogram("Observations/Per Reset", np.asarray(observation), global_step=r)
        if self.v_reward > 0:
            w.add_scalar("Score/Per Reset", self.score, global_step=r)
            for window in self.windows:
                if r > window:
                    w.add_scalar(f"Score/With Window {window}",
                                 float(np.mean(self.score_history[-window:])),
                                 global_step=r - window)
        w.flush()
        self.step_reset += 1
        self.step_cntr, self.score = 0, 0.0
        return observation

    def flush(self) -> None:
        self.file_writer.flush()

    def close(self) -> None:
        self.file_writer.close()
        self.controller.close()
