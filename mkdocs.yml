site_name: cablestatics
site_description: Every equilibrium of a cable-suspended robot, its feasibility and its stability
docs_dir: docs
strict: true
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/cli_reference.py
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Tutorial: tutorial.md
  - Theory: theory.md
  - Command line: cli.md
  - Every equilibrium of any robot: dgp.md
  - Statics and the stability test: stability.md
  - Reproducing the paper: paper.md
  - The 2-2 robot in closed form: twocable.md
  - The inverse problem: inverse.md
  - MuJoCo export and simulation: mujoco.md
  - Falls and where they land: dynamics.md
  - Tracking along a trajectory: tracking.md
  - Workspace atlas: atlas.md
  - Reliability: reliability.md
  - Benchmarks: benchmarks.md
  - Design notes: design.md
  - Architecture: architecture.md
