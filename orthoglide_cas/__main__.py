"""``python -m orthoglide_cas`` runs the command line."""

import sys

from orthoglide_cas.cli import main

sys.exit(main())
