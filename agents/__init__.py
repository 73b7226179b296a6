"""DDPG and the training loop. Knows only gymnasium."""
