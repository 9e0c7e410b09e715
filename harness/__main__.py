"""``python -m icerisk``: the ``icerisk`` command line."""

import sys

from icerisk.cli.main import main

sys.exit(main())
