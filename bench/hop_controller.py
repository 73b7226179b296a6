"""A navigation controller that stamps its side of every step (bench only): the lockstep's
loop, or with Webots' stepping deepbots' loop (step, receive, emit)."""

from __future__ import annotations

import json
import os
import time

from robot_controller.controllers.epuck_navigation import EpuckNavigationController


class Ctrl(EpuckNavigationController):
    def run(self) -> None:
        t = {"r1": [], "r2": [], "r4": [], "r5": []}
        ns, r = time.monotonic_ns, self.robot
        try:
            if r.stepping == "webots":
                while r.step(self.timestep) != -1:
                    t["r4"].append(ns())
                    self.handle_receiver()
                    self.handle_emitter()
                    t["r5"].append(ns())
            else:
                while r.step(self.timestep) != -1:
                    t["r4"].append(ns())
                    self.handle_emitter()
                    t["r5"].append(ns())
                    ok = r.wait_for_packet(self.receiver)
                    t["r1"].append(ns())
                    if ok:
                        self.handle_receiver()
                    t["r2"].append(ns())
        finally:
            with open(os.environ["ZENBOTS_HOP_OUT"], "w") as f:
                json.dump(t, f)
