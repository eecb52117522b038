"""``mwt validate-tuning``: the held-out validation of a tuning study
(``mwt tune ... mode=validate``; see :mod:`mwt.tuning.validation`)."""

from __future__ import annotations

import sys

from mwt.tuning.app import validate_main as main

if __name__ == "__main__":
    sys.exit(main())
