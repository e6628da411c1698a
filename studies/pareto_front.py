"""Pareto front sigma_a vs sigma_F over gamma, with the optima of weight pairs
w_k = 0..1 marked (road C, 60 km/h by default).

Usage: python studies/pareto_front.py --out DIR [--model nonlinear] [quartercar pareto options]
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    defaults = [] if "--road" in args else ["--road", "C"]
    defaults += [] if "--speed" in args else ["--speed", "60"]
    sys.exit(main(["pareto", *defaults, *args]))
