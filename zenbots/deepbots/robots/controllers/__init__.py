"""deepbots.robots.controllers: 1.0 and 0.1 module paths."""
