"""deepbots' ``KeyboardPrinter``: prints ``RESET`` at each reset and ``Done`` at each
episode end. Webots' keyboard (Ctrl-A, Ctrl-R, Ctrl-Y to print the action, reward and
observation) does not exist headless: set ``verbose=True`` to print them every step."""

from __future__ import annotations


class KeyboardPrinter:
    def __init__(self, controller, verbose: bool = False):
        self.controller, self.verbose = controller, verbose

    def __getattr__(self, name: str):
        return getattr(self.__dict__["controller"], name)

    def step(self, action):
        observation, reward, done, info = self.controller.step(action)
        if self.verbose:
            print(f"\nActions: {action}\nRewards: {reward}\nObservations: {observation}")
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
