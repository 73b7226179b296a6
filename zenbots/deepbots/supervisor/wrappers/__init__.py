"""deepbots' wrappers: KeyboardPrinter, TensorboardLogger."""
