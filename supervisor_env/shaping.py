"""Potential-based reward shaping (Ng, Harada and Russell 1999).

``F(s, s') = gamma Phi(s') - Phi(s)`` added to the reward leaves the optimal policy
unchanged: along any path the shaping terms telescope, so a loop that returns to where
it began earns (for ``gamma = 1``) nothing from them. At a terminal ``s'`` the potential
is taken as 0, as the theory needs for episodic tasks.
"""

from __future__ import annotations


def shaping(phi: float, next_phi: float, gamma: float, terminal: bool = False) -> float:
    return (0.0 if terminal else gamma * next_phi) - phi
