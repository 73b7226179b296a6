"""Worked examples: each robot is one controller class, one supervisor class, one world."""
