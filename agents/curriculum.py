"""A curriculum over an env's difficulty: the level rises when the periodic evaluation's
success reaches a threshold (CleanRL-style: one small object, its state in the
checkpoint, so a resumed run continues at the level where it stopped).

The env is told its level through gymnasium's ``set_wrapper_attr("difficulty", level)``:
any env with a settable ``difficulty`` attribute takes part (zenbots' family worlds do).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Curriculum:
    levels: tuple[float, ...]
    promote_at: float = 0.9  # the evaluation success that moves to the next level
    index: int = 0

    def __post_init__(self) -> None:
        if not self.levels:
            raise ValueError("a curriculum needs at least one level")
        if list(self.levels) != sorted(self.levels):
            raise ValueError(f"curriculum levels {list(self.levels)}: expected them in "
                             "increasing difficulty")
        if not 0.0 <= self.promote_at <= 1.0:
            raise ValueError(f"promote_at={self.promote_at!r}: expected a success rate in "
                             "[0, 1]")

    @property
    def level(self) -> float:
        return self.levels[self.index]

    def update(self, success_rate: float) -> bool:
        """After an evaluation at the current level: True when it moved up."""
        if success_rate >= self.promote_at and self.index + 1 < len(self.levels):
            self.index += 1
            return True
        return False

    def apply(self, env) -> None:
        """Set the env's difficulty to the current level."""
        if env is not None:
            env.set_wrapper_attr("difficulty", self.level)
