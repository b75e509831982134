"""python3 -m motionsim.distributed pairwise|evaluate ... (see _cli.py)."""
import sys

from ._cli import main

if __name__ == "__main__":
    sys.exit(main())
