"""The course's exercises, shipped with vmwbc as the package ``vmwbc.exercises``.

In a clone this is ``course/exercises/``; ``vmwbc course copy`` hands them out from the
installed package (:mod:`vmwbc.course.handout`).
"""
