"""The command line: ``cablestatics check``, ``solve``, ``prepare``, ``inverse``, ``plot``,
``view``, ``track``, ``paper``, ``export mujoco``, ``simulate``, ``examples`` and ``bench``.

One module per command group: :mod:`~cablestatics.cli.app` (the group itself, ``check``,
``examples`` and ``bench``), :mod:`~cablestatics.cli.solve`, :mod:`~cablestatics.cli.prepare`,
:mod:`~cablestatics.cli.inverse` (``inverse``, and ``ik``, its earlier name),
:mod:`~cablestatics.cli.plot`, :mod:`~cablestatics.cli.view`, :mod:`~cablestatics.cli.track`,
:mod:`~cablestatics.cli.paper` and :mod:`~cablestatics.cli.mujoco` (``export mujoco``,
``simulate``), over the options they share in :mod:`~cablestatics.cli.common` and the tables
of :mod:`~cablestatics.cli.display`.
"""

from .app import cli, main

__all__ = ["cli", "main"]
