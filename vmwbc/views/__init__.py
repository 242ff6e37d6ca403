"""Views of a run: Rerun recordings of every control step, and the paper's figures."""

from vmwbc.exports import lazy_exports

_MODULES = {
    "explore": ["draw_fig1", "fig1_sliders"],
    "figures": ["fig1_variance_and_weights", "scenario_figure", "static_vs_variable_figure"],
    "joint_limits": ["limit_distances", "limit_figure", "limit_table", "weight_rises"],
    "notebook": ["notebook_viewer", "show_recordings"],
    "recorder": ["Recorder"],
    "sinks": ["file_recording"],
    "snapshot": ["recording_figure"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
