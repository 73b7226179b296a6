site_name: zenbots
site_description: deepbots without Webots - PyBullet physics, Eclipse Zenoh transport, DDPG in PyTorch
docs_dir: docs
site_dir: site
theme:
  name: material
  features: [navigation.sections, content.code.copy]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Write your own robot: own-robot.md
  - World files and the simulator: world-files.md
  - Sim-to-real: sim-to-real.md
  - The deepbots classes and the process model: process-model.md
  - Transport: transport.md
  - The robot on another host: another-host.md
  - Security: security.md
  - Training, evaluation and results: training.md
  - SLAM: slam.md
  - Planners: planners.md
  - Performance: performance.md
  - Many robots at once: scale-out.md
  - Migrating from deepbots: migrating.md
  - The deepbots migration guide: deepbots.md
  - API reference: api.md
  - Results:
      - results/README.md
      - results/table2.md
      - results/seed_recipe.md
      - results/demo.md
      - results/time_to_success.md
      - results/detours.md
      - results/urdf_robots.md
      - results/own_robot.md
      - results/trust.md
      - results/robustness.md
      - results/generalisation.md
      - results/deepbots_tutorials.md
      - results/deepworlds.md
      - results/slam.md
      - results/slam_shaping.md
      - results/planners.md
      - results/planners_slam.md
      - results/vector.md
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: sphinx
            show_source: false
            show_root_heading: true
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
validation:
  links:
    not_found: warn
    unrecognized_links: info
    absolute_links: info
exclude_docs: |
  zenoh/
