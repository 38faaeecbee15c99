"""Stability analysis of glide equilibria (linearisation, modes, atlas, LQR) on python-control."""
