"""The data shipped with vmwbc: scenario files, postures and stored study results.

In a clone this is the top-level ``data/`` folder; the wheel installs it as the package
``vmwbc.data``. Read it through :mod:`vmwbc.package_data`.
"""
