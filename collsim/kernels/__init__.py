"""Numba kernels: integrator, rigid-body dynamics, contact, hydromechanics, one case, a batch.

Kernels take positional float64 arrays laid out by :mod:`collsim.kernels.layout` and never import
the model, I/O or CLI layers (a test enforces it).  They never raise: failures are status codes.
"""
