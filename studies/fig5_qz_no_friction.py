"""Figure 5: as figure 4 with the non-linear model's friction off.

Usage: python studies/fig5_qz_no_friction.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import paper_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(driver_main(sys.argv[1:], ["fig5"], description=__doc__))
