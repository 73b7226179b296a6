"""deepbots' wrappers: KeyboardPrinter, TensorboardLogger."""

from zenbots.deepbots.supervisor.wrappers.keyboard_printer import KeyboardPrinter
from zenbots.deepbots.supervisor.wrappers.tensorboard_wrapper import TensorboardLogger

__all__ = ["KeyboardPrinter", "TensorboardLogger"]
