"""python3 -m kerf: the command-line client (kerf.cli)."""
import sys

from kerf.cli import main

sys.exit(main())
