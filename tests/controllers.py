"""Controller classes for the two-process tests (imported by the controller processes)."""

from __future__ import annotations

import os
import time

from robot_controller.controllers.epuck_navigation import EpuckNavigationController


class GarbageController(EpuckNavigationController):
    """Sends text where numbers are expected."""

    def create_message(self):
        return "1,2,three,4,5,6,7,8"


class WrongCountController(EpuckNavigationController):
    def create_message(self):
        return self.ir()[:5]


class CrashAtStartController(EpuckNavigationController):
    def __init__(self):
        raise RuntimeError("this controller fails on purpose")


class HangController(EpuckNavigationController):
    """Stops answering after a few steps, without dying."""

    def use_message_data(self, message):
        super().use_message_data(message)
        self.n = getattr(self, "n", 0) + 1
        if self.n == 5:
            time.sleep(3600)


class PidController(EpuckNavigationController):
    """Reports its process id in place of ps0, so a test can kill it."""

    def create_message(self):
        return [float(os.getpid()), *self.ir()[1:]]


class FailingController(EpuckNavigationController):
    """Its own code raises on the third action."""

    def use_message_data(self, message):
        self.n = getattr(self, "n", 0) + 1
        if self.n == 3:
            raise ZeroDivisionError("the controller's own bug")
        super().use_message_data(message)
