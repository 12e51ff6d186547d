site_name: redcrl-jsbsim
site_description: JSBSim fixed-wing guidance harness for reinforcement learning (Gymnasium env, REDCRL agent, Tacview and MAVLink replay)
docs_dir: docs
site_dir: site
use_directory_urls: false   # the built site opens from file:// without a server

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo

extra_css:
  - stylesheets/extra.css

hooks:
  - docgen/hook.py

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
            members_order: source
            show_if_no_docstring: false
            heading_level: 2

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight

not_in_nav: |
  /results/comparison.md
  /results/weather/**/*.md

validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    unrecognized_links: warn

nav:
  - Home: index.md
  - User guide:
      - Every job and its command: guide/index.md
      - The environment: guide/environment.md
      - Scenarios: guide/scenarios.md
      - Weather and sensors: guide/weather-and-sensors.md
      - Agents and presets: guide/agents.md
      - SAC and adding a learner: guide/sac.md
      - Training, resume, workers and Ray: guide/training.md
      - Validation, the best policy, early stopping: guide/validation.md
      - Evaluation and the paper's tables: guide/evaluation.md
      - Playback to Tacview, CSV and MAVLink: guide/playback.md
      - The operator in the loop (ground station, Tacview live): guide/ground-station.md
      - Shipped policies: guide/policies.md
      - Policy cards: policy-cards.md
      - Bad input, crashes and interrupts: guide/guarantees.md
      - Stopping, locks and storage: guide/stopping-and-storage.md
      - Installing: guide/install.md
  - Results:
      - lrgde_quick comparison: results/index.md
      - The paper's task (lrgde_default): results/paper-task.md
      - Weather and sensor errors: results/weather.md
      - Learning with rollout workers: results/workers.md
  - Benchmarks: benchmarks.md
  - How the defaults were found: defaults.md
  - Where this differs from the paper: paper-differences.md
  - Architecture: ARCHITECTURE.md
  - Reference:
      - Scenario file: reference/scenario.md
      - Aircraft file: reference/aircraft.md
      - Agent config: reference/agent-config.md
      - Command line: reference/cli.md
  - API:
      - The package: api/package.md
      - env: api/env.md
      - scenario: api/scenario.md
      - world: api/world.md
      - flight: api/flight.md
      - guidance: api/guidance.md
      - agent: api/agent.md
      - episodes: api/episodes.md
      - training: api/training.md
      - experiments: api/experiments.md
      - export: api/export.md
      - commands: api/commands.md
  - Changelog: changelog.md
