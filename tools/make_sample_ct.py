#!/usr/bin/python3
"""Converts the InVesalius example head CT (Debian package invesalius-examples, "ProMED CT 0051", GPL-2)
into SIV's sample volume, a gzip NRRD.

Cranium.inv3 is a gzip-compressed tar. Its main.plist gives the matrix file, its dtype (int16), its shape
in C order (108, 256, 256) = (z, y, x) and the spacing (x, y, z) in mm; matrix.dat holds the samples,
little-endian, x fastest. The voxel order is kept exactly (no axis flips); the values are Hounsfield units.
Its rows run from the back of the head to the face (the face lies at high y), so the NRRD's y axis points
anterior: space direction (0, -sy, 0), with the origin moved so that world y (posterior) stays positive.
Left and right cannot be told apart in this scan's anatomy; x is kept as stored (patient's left).

Usage: make_sample_ct.py [INV3] [OUT.nrrd]   (defaults: the Debian package's file, share/sample/cranium.nrrd)
Writes to a temporary file and renames it into place, so an interrupted run leaves nothing half-written.
"""
import gzip
import os
import plistlib
import sys
import tarfile

DEFAULT_INV3 = "/usr/share/doc/invesalius-examples/examples/Cranium.inv3"
DEFAULT_OUT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "share", "sample", "cranium.nrrd")


def fail(message):
    print(f"make_sample_ct: {message}", file=sys.stderr)
    sys.exit(2)


def member(tar, name):
    for m in tar.getmembers():
        if os.path.basename(m.name) == name:
            return tar.extractfile(m).read()
    fail(f"{tar.name}: no {name} inside")


def main():
    inv3 = sys.argv[1] if len(sys.argv) > 1 else DEFAULT_INV3
    out = os.path.normpath(sys.argv[2] if len(sys.argv) > 2 else DEFAULT_OUT)
    if not os.path.exists(inv3):
        fail(f"{inv3}: not found (install the Debian package invesalius-examples)")
    with tarfile.open(inv3, "r:gz") as tar:
        plist = plistlib.loads(member(tar, "main.plist"))
        matrix = plist["matrix"]
        if matrix["dtype"] != "int16":
            fail(f"{inv3}: main.plist: matrix.dtype is {matrix['dtype']}, expected int16")
        nz, ny, nx = (int(s) for s in matrix["shape"])
        sx, sy, sz = (float(s) for s in plist["spacing"])
        data = member(tar, matrix["filename"])
    if len(data) != nx * ny * nz * 2:
        fail(f"{inv3}: {matrix['filename']}: {len(data)} bytes, main.plist declares {nx}x{ny}x{nz} int16")

    header = (
        "NRRD0004\n"
        f"# {plist.get('name', 'CT')} ({plist.get('modality', 'CT')}), from InVesalius' Cranium.inv3 (GPL-2)\n"
        "# Converted by tools/make_sample_ct.py: voxel order as in matrix.dat, values in Hounsfield units;\n"
        "# rows run posterior to anterior, hence the negative y direction\n"
        "type: short\n"
        "dimension: 3\n"
        "space: left-posterior-superior\n"
        f"sizes: {nx} {ny} {nz}\n"
        f"space directions: ({sx!r},0,0) (0,{-sy!r},0) (0,0,{sz!r})\n"
        "kinds: domain domain domain\n"
        "endian: little\n"
        "encoding: gzip\n"
        f"space origin: (0,{(ny - 1) * sy!r},0)\n"
        "sample units: HU\n"
        f"window:={plist.get('window_level', -18.0)!r} {plist.get('window_width', 406.0)!r}\n"
        "\n"
    )
    os.makedirs(os.path.dirname(out), exist_ok=True)
    tmp = out + ".tmp-%d" % os.getpid()
    try:
        with open(tmp, "wb") as f:
            f.write(header.encode("ascii"))
            f.write(gzip.compress(data, compresslevel=6, mtime=0))
        os.replace(tmp, out)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    print(f"wrote {out}: {nx} x {ny} x {nz} int16, spacing {sx:g} {sy:g} {sz:g} mm")


if __name__ == "__main__":
    main()
