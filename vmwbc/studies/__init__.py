"""Studies made of many runs: the paper's reproduction, study files run by one engine, speed."""

from vmwbc.exports import lazy_exports

_MODULES = {
    "reproduce": ["recorded_runs", "reproduce"],
}
__getattr__, __dir__ = lazy_exports(__name__, globals(), _MODULES)
__all__ = sorted(name for names in _MODULES.values() for name in names)
