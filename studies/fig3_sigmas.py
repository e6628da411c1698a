"""Figure 3: sigma_a and sigma_F vs gamma on road C, linear and non-linear.

Usage: python studies/fig3_sigmas.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import paper_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(driver_main(sys.argv[1:], ["fig3"], description=__doc__))
