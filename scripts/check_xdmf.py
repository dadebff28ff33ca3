#!/usr/bin/env python3
"""Checks that an XDMF sidecar opens in ParaView as written: reads every dataset it references.

    python3 scripts/check_xdmf.py runs/dam_break_3d_obstacle/dam_break_3d_obstacle.xdmf

For every time step (a Uniform grid of the Temporal collection): the time is ascending; the
Polyvertex topology's element count is the particle count; the geometry is XY in 2D and XYZ in
3D, with as many columns; every DataItem names an HDF5 file next to the sidecar and a dataset in
it whose shape and number type (Float/Int/UInt and byte precision) are what the item declares;
a Vector attribute has the geometry's components, a Scalar one none. Prints one line per problem
and exits 1 if there is any, else prints a summary.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

KINDS = {"Float": "f", "Int": "i", "UInt": "u", "Char": "i", "UChar": "u"}


def check(xdmf):
    """The list of problems of the sidecar at `xdmf` (empty: ParaView reads all of it)."""
    xdmf = Path(xdmf)
    problems = []
    root = ET.parse(xdmf).getroot()
    grids = root.findall("./Domain/Grid/Grid")
    if not grids:
        return [f"{xdmf}: no time steps"]
    files = {}
    last_time = -np.inf
    try:
        for grid in grids:
            name = grid.get("Name")
            time = float(grid.find("Time").get("Value"))
            if time <= last_time:
                problems.append(f"{name}: time {time} does not follow {last_time}")
            last_time = time
            n = int(grid.find("Topology").get("NumberOfElements"))
            geometry = grid.find("Geometry")
            columns = {"XY": 2, "XYZ": 3}.get(geometry.get("GeometryType"))
            if columns is None:
                problems.append(f"{name}: geometry type {geometry.get('GeometryType')}")
                continue
            items = [("geometry", geometry.find("DataItem"), (n, columns))]
            for attribute in grid.findall("Attribute"):
                shape = {"Vector": (n, columns), "Scalar": (n,)}.get(attribute.get("AttributeType"))
                if shape is None:
                    problems.append(f"{name}/{attribute.get('Name')}: type {attribute.get('AttributeType')}")
                    continue
                items.append((attribute.get("Name"), attribute.find("DataItem"), shape))
            for what, item, shape in items:
                declared = tuple(int(d) for d in item.get("Dimensions").split())
                if declared != shape:
                    problems.append(f"{name}/{what}: declares {declared}, the grid needs {shape}")
                if item.get("Format") != "HDF":
                    problems.append(f"{name}/{what}: format {item.get('Format')}")
                    continue
                file, _, dataset = item.text.strip().partition(":")
                if file not in files:
                    path = xdmf.parent / file
                    if not path.is_file():
                        problems.append(f"{name}/{what}: {path} is missing")
                        continue
                    files[file] = h5py.File(path, "r")
                if dataset not in files[file]:
                    problems.append(f"{name}/{what}: {file} has no {dataset}")
                    continue
                data = files[file][dataset]
                if data.shape != declared:
                    problems.append(f"{name}/{what}: {dataset} is {data.shape}, declared {declared}")
                kind = KINDS.get(item.get("NumberType", "Float"))
                precision = int(item.get("Precision", "4"))
                if data.dtype.kind != kind or data.dtype.itemsize != precision:
                    problems.append(f"{name}/{what}: {dataset} is {data.dtype}, declared "
                                    f"{item.get('NumberType')} {precision}")
                # Read it all, as ParaView does: a truncated or unreadable dataset fails here.
                values = data[...]
                if values.dtype.kind == "f" and not np.isfinite(values).all():
                    problems.append(f"{name}/{what}: {dataset} holds non-finite values")
    finally:
        for f in files.values():
            f.close()
    return problems


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    grids = ET.parse(sys.argv[1]).getroot().findall("./Domain/Grid/Grid")
    print(f"{sys.argv[1]}: {len(grids)} time steps, every referenced dataset read")


if __name__ == "__main__":
    main()
