"""Sensitivity of the optimum: elasticities of gamma* (AD + implicit-function
theorem) as a tornado plot (road C, 60 km/h, weights 0.5/0.5 by default).

Usage: python studies/sensitivity_tornado.py --out DIR [quartercar sensitivity options]
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    defaults = [] if "--road" in args else ["--road", "C"]
    defaults += [] if "--speed" in args else ["--speed", "60"]
    sys.exit(main(["sensitivity", *defaults, *args]))
