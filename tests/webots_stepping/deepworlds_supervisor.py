"""A supervisor program of deepworlds' shape (zenbots' own code): Webots' ``controller``
module beside deepbots', a ``step`` that advances before it emits (pit_escape's), a
KeyboardPrinter subclass that reads the keyboard, no spaces set, and no ``env.close()``
at the end, as deepworlds' scripts end."""

import sys

from controller import Keyboard, Supervisor

from zenbots.deepbots.supervisor import CSVSupervisorEnv
from zenbots.deepbots.supervisor.wrappers import KeyboardPrinter, TensorboardLogger


class EchoSupervisor(CSVSupervisorEnv):
    def __init__(self):
        super().__init__()
        self.robot = self.getFromDef("ROBOT")

    def get_observations(self):
        message = self.handle_receiver()
        return message if message is not None else self.get_default_observation()

    def get_default_observation(self):
        return ["0.0", "0", "none"]

    def get_reward(self, action=None):
        return 0.0

    def is_done(self):
        return False

    def get_info(self):
        return None

    def step(self, action, repeat_steps=1):
        for _ in range(repeat_steps):
            if super(Supervisor, self).step(self.timestep) == -1:
                sys.exit()
            self.handle_emitter(action)
        return self.get_observations(), self.get_reward(action), self.is_done(), None


class Printer(KeyboardPrinter):
    def step(self, action):
        assert self.keyboard.getKey() == -1 and Keyboard.CONTROL == 0x20000
        return super().step(action)


assert TensorboardLogger is not None
env = Printer(EchoSupervisor())
for episode in range(2):
    observation = env.reset()
    for k in range(1, 11):
        observation, reward, done, info = env.step([f"tag{k}"])
    print(f"episode {episode}: time {observation[0]} count {observation[1]} last "
          f"{observation[2]}", flush=True)
