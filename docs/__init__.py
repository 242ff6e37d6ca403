"""The pages of ``docs/`` that the lessons link to, shipped with vmwbc as ``vmwbc.docs``.

``vmwbc course copy`` puts them beside the copied lessons, where their links expect them
(:mod:`vmwbc.course.handout`).
"""
