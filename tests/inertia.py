"""Inertia of a symmetric matrix and the stability class it gives, computed independently of the
package, for the tests that check its classes."""

from __future__ import annotations

import numpy as np


def inertia(eigenvalues: np.ndarray, tol: float) -> tuple[int, int, int]:
    """Counts of positive, negative and zero (``|mu| <= tol``) eigenvalues."""
    eigenvalues = np.asarray(eigenvalues, dtype=float)
    positive = int(np.sum(eigenvalues > tol))
    negative = int(np.sum(eigenvalues < -tol))
    return positive, negative, len(eigenvalues) - positive - negative


def class_of(counts: tuple[int, int, int]) -> str:
    """Stability class of a reduced Hessian from its inertia; ``rigid`` when it is empty."""
    positive, negative, zero = counts
    if positive + negative + zero == 0:
        return "rigid"
    if negative == 0:
        return ">" if zero == 0 else ">="
    if positive == 0:
        return "<" if zero == 0 else "<="
    return "<>"
