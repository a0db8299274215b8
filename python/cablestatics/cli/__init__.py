"""The command line: ``cablestatics check``, ``solve``, ``prepare``, ``ik``, ``plot``,
``view``, ``track``, ``paper``, ``export mujoco``, ``simulate``, ``examples`` and ``bench``.

One module per command group: :mod:`~cablestatics.cli.app` (the group itself, ``check``,
``examples`` and ``bench``), :mod:`~cablestatics.cli.solve` (``solve``, ``ik``, ``plot``),
:mod:`~cablestatics.cli.prepare`, :mod:`~cablestatics.cli.view`,
:mod:`~cablestatics.cli.track`, :mod:`~cablestatics.cli.paper` and
:mod:`~cablestatics.cli.mujoco` (``export mujoco``, ``simulate``), over the options they
share in :mod:`~cablestatics.cli.common`.
"""

from .app import cli, main

__all__ = ["cli", "main"]
