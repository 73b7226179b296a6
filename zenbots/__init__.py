"""zenbots: deepbots without Webots (PyBullet + Eclipse Zenoh + PyTorch)."""

__version__ = "0.1.0"
