"""Asymmetric damper: optimum relative damping gamma and rebound/compression ratio
r = kappa_r / kappa_c of the non-linear model (two-variable Ipopt NLP, checked
against a 2-D grid), for roads B, C, D at 30-120 km/h; figure of Qz over (gamma, r)
for road C at 60 km/h.

Usage: python studies/asymmetric_damper.py --out DIR [--quick] [--params FILE.toml]
"""

import sys

from quartercar.cli.drivers import asymmetric_driver_main as driver_main

if __name__ == "__main__":
    sys.exit(driver_main(sys.argv[1:], description=__doc__))
