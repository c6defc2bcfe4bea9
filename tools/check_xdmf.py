#!/usr/bin/python3
"""Check the XDMF files of a run the way a reader (ParaView) will use them.

Usage: /usr/bin/python3 tools/check_xdmf.py RUN [FILE.xdmf ...]

Parses RUN/capsules.xdmf and RUN/fields.xdmf (or the files given) as XML and
checks, for every grid of the temporal collection: a Time value; a topology
and geometry; every DataItem with Format="HDF" names an existing HDF5 file
and dataset whose shape equals the stated Dimensions; inline XML DataItems
hold as many numbers as stated; node attributes have as many entries as the
geometry has points (cells as the topology has elements). Prints one line
per file and exits 1 on the first problem. Uses Debian's python3-h5py.
"""
import os
import sys
import xml.etree.ElementTree as ET

import h5py


def fail(msg):
    print("error:", msg)
    sys.exit(1)


def dims(item):
    return tuple(int(d) for d in item.get("Dimensions").split())


def check_item(run, item, where):
    shape = dims(item)
    if item.get("Format") == "HDF":
        file, _, path = item.text.strip().partition(":")
        full = os.path.join(run, file)
        if not os.path.exists(full):
            fail(f"{where}: missing file {file}")
        with h5py.File(full, "r") as h5:
            if path not in h5:
                fail(f"{where}: {file} has no dataset {path}")
            if h5[path].shape != shape:
                fail(f"{where}: {file}:{path} has shape {h5[path].shape}, XDMF says {shape}")
    else:
        values = item.text.split()
        n = 1
        for d in shape:
            n *= d
        if len(values) != n:
            fail(f"{where}: inline item has {len(values)} values, Dimensions say {n}")
    return shape


def check_uniform(run, grid, where):
    topo, geo = grid.find("Topology"), grid.find("Geometry")
    if topo is None or geo is None:
        fail(f"{where}: no Topology or Geometry")
    kind = topo.get("TopologyType")
    if kind in ("3DCoRectMesh", "2DCoRectMesh"):
        points = 1
        for d in topo.get("Dimensions").split():
            points *= int(d)
        cells = None
        for item in geo.findall("DataItem"):
            if len(check_item(run, item, where)) != 1 or dims(item)[0] != (3 if kind[0] == "3" else 2):
                fail(f"{where}: origin/spacing of a {kind} must have {kind[0]} values")
    elif kind == "Triangle":
        cells = check_item(run, topo.find("DataItem"), where)[0]
        if int(topo.get("NumberOfElements")) != cells:
            fail(f"{where}: NumberOfElements differs from the triangles dataset")
        points = check_item(run, geo.find("DataItem"), where)[0]
    else:
        fail(f"{where}: unexpected topology {kind}")
    for a in grid.findall("Attribute"):
        shape = check_item(run, a.find("DataItem"), f"{where}/{a.get('Name')}")
        expected = points if a.get("Center") == "Node" else cells
        count = 1
        for d in (shape if a.get("AttributeType") == "Scalar" else shape[:-1]):
            count *= d
        if count != expected:
            fail(f"{where}/{a.get('Name')}: {count} values for {expected} {a.get('Center').lower()}s")


def check(run, path):
    root = ET.parse(path).getroot()
    series = root.find("Domain/Grid")
    if series is None or series.get("CollectionType") != "Temporal":
        fail(f"{path}: no temporal collection")
    steps = series.findall("Grid")
    times = []
    for step in steps:
        t = step.find("Time")
        if t is None:
            fail(f"{path}: grid {step.get('Name')} has no Time")
        times.append(float(t.get("Value")))
        children = step.findall("Grid") if step.get("GridType") == "Collection" else [step]
        for g in children:
            check_uniform(run, g, f"{os.path.basename(path)}:{step.get('Name')}/{g.get('Name')}")
    if times != sorted(times):
        fail(f"{path}: times are not increasing")
    print(f"{path}: {len(steps)} steps OK")


def main(argv):
    if not argv:
        sys.exit(__doc__)
    run = argv[0]
    files = argv[1:] or [os.path.join(run, f) for f in ("capsules.xdmf", "fields.xdmf") if os.path.exists(os.path.join(run, f))]
    if not files:
        fail(f"no XDMF files in {run}")
    for f in files:
        check(run, f)


if __name__ == "__main__":
    main(sys.argv[1:])
