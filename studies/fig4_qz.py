"""Figure 4: Qz vs gamma, linear left, non-linear with friction right, both weight sets.

Usage: python studies/fig4_qz.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import paper_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(driver_main(sys.argv[1:], ["fig4"], description=__doc__))
