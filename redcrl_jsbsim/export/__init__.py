"""Episode recording, playback and export: Tacview ACMI / CSV, MAVLink to ground stations, trajectory plots.

- :mod:`~redcrl_jsbsim.export.recording`: the episode file format (``load_recording``, ``save_recording``).
- :mod:`~redcrl_jsbsim.export.capture`: env snapshots -> recording tables.
- :mod:`~redcrl_jsbsim.export.observers`: ``EpisodeRecorder`` and ``MavlinkObserver`` for
  :func:`redcrl_jsbsim.episodes.iter_episodes` (``evaluate.py --record / --mavlink``).
- :mod:`~redcrl_jsbsim.export.events`: sector / outcome / stage events from the env's ``info``.
- :mod:`~redcrl_jsbsim.export.acmi`, :mod:`~redcrl_jsbsim.export.tacview_csv`: Tacview files.
- :mod:`~redcrl_jsbsim.export.mavlink_transport`, :mod:`~redcrl_jsbsim.export.mavlink_link`,
  :mod:`~redcrl_jsbsim.export.pacer`: the MAVLink 2 vehicle, live or played back at a speed factor.
- :mod:`~redcrl_jsbsim.export.plot_trajectory`: the paper's Fig. 12 style top-down plot.
- :mod:`~redcrl_jsbsim.export.verify`: re-simulation of a recording through the real env.

The CLI is ``python -m redcrl_jsbsim.playback``. Submodules import their heavy
dependencies (pymavlink, matplotlib, the env) only when used.
"""

from redcrl_jsbsim.export.recording import Recording, load_recording, save_recording

__all__ = ["Recording", "load_recording", "save_recording"]
