"""``python -m pglsolver.cli`` = ``pgl``."""

import sys

from pglsolver.cli import main

sys.exit(main())
