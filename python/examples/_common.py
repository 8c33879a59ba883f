"""Shared bits of the examples: the command line (--quick, --out) and the paths."""
import argparse
import os
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
EXPERIMENTS = SOURCE_DIR / "experiments"


def arguments(description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--quick", action="store_true", help="a much shorter run (for the tests): same figure, less time")
    p.add_argument("--out", default="out/python_examples", help="folder for the PNG (default out/python_examples)")
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    return args


def link_polygon(model, traj, row):
    """The link end points (x, y) of the chain at one trajectory row.

    Link 0 (the tail) starts at the base point (base_x_m, base_y_m) with the
    base heading; joint i adds phi_i to the heading of link i.
    """
    import numpy as np
    lengths = model.link_length
    heading = traj["base_heading_rad"][row]
    x, y = [traj["base_x_m"][row]], [traj["base_y_m"][row]]
    for i, length in enumerate(lengths):
        if i > 0:
            heading += traj[f"phi_{i}_rad"][row]
        x.append(x[-1] + length * np.cos(heading))
        y.append(y[-1] + length * np.sin(heading))
    return np.array(x), np.array(y)
