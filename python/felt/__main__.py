"""python3 -m felt: the felt command line (run, check, help, ...)."""

import sys

from . import _felt

sys.exit(_felt.cli(["felt"] + sys.argv[1:]))
