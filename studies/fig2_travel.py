"""Figure 2: sigma_uz vs gamma for roads B, C, D, linear solid, non-linear dashed,
with the travel limit r_zg/6.

Usage: python studies/fig2_travel.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import paper_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(driver_main(sys.argv[1:], ["fig2"], description=__doc__))
