"""The course's solutions, shipped with vmwbc as the package ``vmwbc.solutions``.

In a clone this is ``course/solutions/``; ``vmwbc course copy`` hands them out from the
installed package (:mod:`vmwbc.course.handout`), or leaves them out with ``--no-solutions``.
"""
