"""zenbots: deepbots without Webots (PyBullet + Eclipse Zenoh + PyTorch).

Importing it registers the bundled tasks with gymnasium (``zenbots/EpuckNavigation-v0``,
``zenbots/CartPole-v0``), without loading the simulator; a robot-only install, which has
no gymnasium, skips that.
"""

__version__ = "0.1.0"

try:
    import gymnasium as _gymnasium  # noqa: F401
except ImportError:  # a robot host: no envs to register
    pass
else:
    from supervisor_env.registration import register_envs as _register

    _register()
