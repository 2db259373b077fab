#!/usr/bin/python3
"""refread.py OUT FILE... - an independent reader of VolPack .den and
MetaImage (.mha, .mhd) files, written from the formats' descriptions with
numpy, zlib and nothing of vlib, for test_realfiles.c to check vlib's
readers against.

For the i-th FILE it writes OUT.i, the voxels as little-endian float64
(x fastest, then y, then z, channels innermost), and prints one line:
"X Y Z K CX CY CZ" (dimensions, channels, cell sizes).  Exit status 1
with a message on stderr when a file cannot be read.
"""
import os
import struct
import sys
import zlib

import numpy as np


def read_den(path):
    """VolPack .den: 62-byte header of shorts in the writer's byte order
    (map_version 1), map_len[3] at byte 50, int map_length at 58, then
    uint8 densities."""
    raw = open(path, "rb").read()
    (ver,) = struct.unpack_from("<h", raw, 0)
    end = {1: "<", 0x0100: ">"}[ver]
    fields = struct.unpack_from(end + "h27hhi", raw, 0)
    nx, ny, nz = fields[25:28]
    count = fields[29]
    if count != nx * ny * nz or len(raw) < 62 + count:
        raise ValueError("inconsistent .den header")
    data = np.frombuffer(raw, dtype=np.uint8, count=count, offset=62)
    return (nx, ny, nz), 1, (1.0, 1.0, 1.0), data


META_TYPES = {"MET_UCHAR": "u1", "MET_CHAR": "i1", "MET_USHORT": "u2", "MET_SHORT": "i2",
              "MET_UINT": "u4", "MET_INT": "i4", "MET_FLOAT": "f4", "MET_DOUBLE": "f8"}


def read_meta(path):
    """MetaImage: "Key = value" lines up to ElementDataFile, then the data
    (LOCAL: right after the header; else the named file)."""
    raw = open(path, "rb").read()
    keys, pos = {}, 0
    while True:
        nl = raw.index(b"\n", pos)
        key, _, value = raw[pos:nl].decode("ascii").partition("=")
        keys[key.strip()] = value.strip()
        pos = nl + 1
        if key.strip() == "ElementDataFile":
            break
    nd = int(keys["NDims"])
    dims = [int(v) for v in keys["DimSize"].split()] + [1] * (3 - nd)
    cells = [float(v) for v in keys.get("ElementSpacing", "1 " * nd).split()] + [1.0] * (3 - nd)
    k = int(keys.get("ElementNumberOfChannels", "1"))
    msb = keys.get("BinaryDataByteOrderMSB", keys.get("ElementByteOrderMSB", "False"))
    dtype = np.dtype((">" if msb.lower() == "true" else "<") + META_TYPES[keys["ElementType"]])
    if keys["ElementDataFile"].upper() == "LOCAL":
        payload = raw[pos:]
    else:
        other = os.path.join(os.path.dirname(path), keys["ElementDataFile"])
        payload = open(other, "rb").read()
    count = dims[0] * dims[1] * dims[2] * k
    if keys.get("CompressedData", "False").lower() == "true":
        payload = zlib.decompress(payload)
    data = np.frombuffer(payload, dtype=dtype, count=count)
    return tuple(dims), k, tuple(cells), data


def main():
    out = sys.argv[1]
    for i, path in enumerate(sys.argv[2:]):
        with open(path, "rb") as f:
            head = f.read(2)
        try:
            if struct.unpack("<h", head)[0] in (1, 0x0100):
                dims, k, cells, data = read_den(path)
            else:
                dims, k, cells, data = read_meta(path)
        except (ValueError, KeyError, OSError, zlib.error) as e:
            sys.exit("refread.py: %s: %s" % (path, e))
        data.astype("<f8").tofile("%s.%d" % (out, i))
        print("%d %d %d %d %.17g %.17g %.17g" % (dims + (k,) + cells))


main()
