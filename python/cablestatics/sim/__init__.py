"""Physics simulation in MuJoCo: the robot as an MJCF model, drops and perturbations
(:mod:`~cablestatics.sim.mujoco`) and trajectories played in it
(:mod:`~cablestatics.sim.track`). MuJoCo is imported only when a simulation runs."""
