"""Confidence of the non-linear optimum: gamma* over independent road
realisations, mean and 95 % intervals against road length (road B, 30 km/h
by default).

Usage: python studies/optimum_spread.py --out DIR [quartercar confidence options]
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    defaults = [] if "--road" in args else ["--road", "B"]
    defaults += [] if "--speed" in args else ["--speed", "30"]
    sys.exit(main(["confidence", *defaults, *args]))
