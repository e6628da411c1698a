"""How far the linear optimum moves when sigma_a is ISO 2631-1 W_k weighted:
`quartercar optimize` for the paper's roads and speeds, unweighted and weighted.

Usage: python studies/iso2631_shift.py [--json]
"""

import sys

from quartercar.cli import main

if __name__ == "__main__":
    code = main(["optimize", "--model", "linear", *sys.argv[1:]])
    code = code or main(["optimize", "--model", "linear", "--comfort", "iso2631", *sys.argv[1:]])
    sys.exit(code)
