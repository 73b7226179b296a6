"""deepbots' ``KeyboardPrinter``: prints ``RESET`` at each reset and ``Done`` at each
episode end, and the action, reward or observation on Ctrl-A, Ctrl-R, Ctrl-Y. zenbots is
headless, so ``self.keyboard`` (Webots' ``Keyboard``, which subclasses may read) never has
a key: set ``verbose=True`` to print all three every step."""

from __future__ import annotations

from robot_controller.webots import Keyboard


class KeyboardPrinter:
    def __init__(self, controller, verbose: bool = False):
        self.controller, self.verbose = controller, verbose
        self.keyboard = Keyboard()
        self.keyboard.enable(controller.timestep)

    def __getattr__(self, name: str):
        return getattr(self.__dict__["controller"], name)

    def step(self, action):
        observation, reward, done, info = self.controller.step(action)
        key = self.keyboard.getKey()
        if self.verbose or key == Keyboard.CONTROL + ord("A"):
            print(f"\nActions: {action}")
        if self.verbose or key == Keyboard.CONTROL + ord("R"):
            print(f"\nRewards: {reward}")
        if self.verbose or key == Keyboard.CONTROL + ord("Y"):
            print(f"\nObservations: {observation}")
        if done:
            print("Done")
        return observation, reward, done, info

    def is_done(self) -> bool:
        done = self.controller.is_done()
        if done:
            print("Done")
        return done

    def reset(self, **kw):
        print("RESET")
        return self.controller.reset(**kw)
