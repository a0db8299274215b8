"""Pictures: 2-D figures (:mod:`~cablestatics.viz.plot2d`), 3-D figures
(:mod:`~cablestatics.viz.plot3d`, drawn by :mod:`~cablestatics.viz.draw3d`) over a shared scene
(:mod:`~cablestatics.viz.scene`) and style (:mod:`~cablestatics.viz.style`), labels kept apart
(:mod:`~cablestatics.viz.labels`), tracked trajectories (:mod:`~cablestatics.viz.track`), maps of
an atlas (:mod:`~cablestatics.viz.atlas`) and interactive HTML (:mod:`~cablestatics.viz.html`, and
the stable volume of an atlas :mod:`~cablestatics.viz.atlas_html`). Each needs matplotlib or
plotly, which are imported only with these modules."""
