"""`python3 -m quadsim run configs/trot.yaml --out X --set k=v ...`: the `quadsim` command line."""
import sys

from ._quadsim import main

if __name__ == "__main__":
    sys.exit(main(["quadsim"] + sys.argv[1:]))
