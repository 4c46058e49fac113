"""Verified reports for planar robot-arm dynamics assignments: derive, check, render."""

__version__ = "0.1.0"
