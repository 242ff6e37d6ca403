"""The lessons, shipped with vmwbc as the package ``vmwbc.lessons`` (their stored ``.ipynb``).

In a clone this is the top-level ``notebooks/`` folder; ``vmwbc course copy`` hands the lessons
out from the installed package (:mod:`vmwbc.course.handout`).
"""
