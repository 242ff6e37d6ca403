"""Settings shared by the whole suite.

Property tests are reproducible: the ``reproducible`` profile, the default, derandomises
hypothesis (every run tries the same examples, so a test cannot pass on one run and fail on the
next) and keeps no example database. To search for new counterexamples while developing, run
with ``HYPOTHESIS_PROFILE=explore``; add what it finds to the test as an ``@example``.
"""

import os

from hypothesis import settings

settings.register_profile("reproducible", derandomize=True, database=None, print_blob=True)
settings.register_profile("explore", max_examples=1000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "reproducible"))
