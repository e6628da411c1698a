"""Optimum gamma against the dry friction force F_T (0-300 N), roads B, C, D at
every speed: how much viscous damping the friction replaces.

Usage: python studies/friction_sweep.py --out DIR [quartercar friction options]
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    sys.exit(main(["friction", "--road", "B", "--road", "C", "--road", "D", *sys.argv[1:]]))
