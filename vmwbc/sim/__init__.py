"""The simulation: the iCub standing in PyBullet under torque control, and pushes on it."""

from vmwbc.exports import lazy_exports

_MODULES = {
    "pushes": ["Push", "parse_push"],
    "world": ["TIME_STEP", "World"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
