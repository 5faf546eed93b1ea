"""The notebooks' checkpoints: each ``nbNN.py`` declares ``CHECKPOINTS``."""
