"""Tables of optima, eq. 16-17 and the comparison with the paper: report.md,
results.json and results.csv (all three model variants).

Usage: python studies/table_optima.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import paper_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(
        driver_main(sys.argv[1:], ["report.md", "results.json", "results.csv"], description=__doc__)
    )
