"""`python -m striptheory` runs the command line (striptheory.cli)."""

import sys

from striptheory.cli import main

sys.exit(main())
