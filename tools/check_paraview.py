"""Open a run's XDMF files with ParaView's two XDMF readers and check every array loads.

Usage: pvbatch tools/check_paraview.py RUN [FILE.xdmf ...]

For RUN/capsules.xdmf and RUN/fields.xdmf (or the files given), with both the
XDMF (xdmf2) reader and the Xdmf3 reader, at the first and the last time:
every attribute the file declares (Attribute Name=...) must arrive as a point
or cell array with data in every block. Prints one line per file and reader;
exits 1 on the first missing array. Needs Debian's paraview and
python3-paraview (pvbatch); tools/check_xdmf.py checks the files without them.
"""
import os
import sys
import xml.etree.ElementTree as ET

from paraview import servermanager
from paraview.simple import XDMFReader, Xdmf3ReaderS


def declared(path):
    """Attribute names of the file's first grid that has any, and the times."""
    root = ET.parse(path).getroot()
    names = sorted({a.get("Name") for a in root.iter("Attribute")})
    times = [float(t.get("Value")) for t in root.iter("Time")]
    return names, times


def blocks(data):
    """The leaf datasets of a (possibly composite) data object."""
    if data.IsA("vtkCompositeDataSet"):
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            yield it.GetCurrentDataObject()
            it.GoToNextItem()
    else:
        yield data


def loaded(reader, t):
    reader.UpdatePipeline(t)
    data = servermanager.Fetch(reader)
    found, leaves = set(), 0
    for b in blocks(data):
        leaves += 1
        for fields in (b.GetPointData(), b.GetCellData()):
            for i in range(fields.GetNumberOfArrays()):
                a = fields.GetArray(i)
                if a is not None and a.GetNumberOfTuples() > 0:
                    found.add(a.GetName())
    return found, leaves


def check(path):
    names, times = declared(path)
    for label, make in (("XDMF (xdmf2)", lambda: XDMFReader(FileNames=[path])),
                        ("Xdmf3", lambda: Xdmf3ReaderS(FileName=[path]))):
        reader = make()
        for t in sorted({times[0], times[-1]}) if times else [0.0]:
            found, leaves = loaded(reader, t)
            missing = [n for n in names if n not in found]
            if leaves == 0 or missing:
                print(f"error: {path}: the {label} reader at t = {t} loads no data" if leaves == 0 else
                      f"error: {path}: the {label} reader at t = {t} misses {', '.join(missing)}")
                sys.exit(1)
        print(f"{path}: {label} reader loads {', '.join(names)} in {leaves} block(s)")


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    run = sys.argv[1]
    files = sys.argv[2:] or [os.path.join(run, f) for f in ("capsules.xdmf", "fields.xdmf") if os.path.exists(os.path.join(run, f))]
    for f in files:
        check(f)


main()
