"""Reads heartcal's .vtu and .vtp files in the verification scripts (numpy only)."""
import re
import struct
import zlib

import numpy as np

_TYPES = {"Float64": np.float64, "Int64": np.int64, "Int32": np.int32, "UInt8": np.uint8}


def read_arrays(path):
    """Every data array of a VTK XML file with zlib-compressed appended data, as heartcal
    writes them (meshio 5.0 stops at their FieldData), by name, flat. Of two arrays of one
    name the later is kept: a .vtp's `connectivity` is its Polys', after the empty Verts'."""
    raw = open(path, "rb").read()
    head, _, rest = raw.partition(b'<AppendedData encoding="raw">')
    data = rest[rest.index(b"_") + 1:]
    header = "<Q" if b'header_type="UInt64"' in head else "<I"
    hsize = struct.calcsize(header)
    text = head.decode()
    if 'Name="length_unit"' not in text:
        raise SystemExit(path + ": no length_unit")
    arrays = {}
    for tag in re.findall(r"<DataArray[^>]*>", text):
        name = re.search(r'Name="([^"]*)"', tag).group(1)
        off = int(re.search(r'offset="(\d+)"', tag).group(1))
        nblocks = struct.unpack_from(header, data, off)[0]
        sizes = struct.unpack_from(header[0] + header[1] * (3 + nblocks), data, off)[3:]
        pos, out = off + hsize * (3 + nblocks), b""
        for n in sizes:
            out += zlib.decompress(data[pos:pos + n])
            pos += n
        arrays[name] = np.frombuffer(out, dtype=_TYPES[re.search(r'type="(\w+)"', tag).group(1)])
    return arrays


def read_vtu(path, point_arrays=()):
    """Points (mm), tetrahedra and the named point arrays of a heartcal .vtu."""
    a = read_arrays(path)
    points = a["Points"].reshape(-1, 3)
    cells = a["connectivity"].reshape(-1, 4)
    return points, cells, [a[n].astype(np.float64).reshape(len(points), -1) for n in point_arrays]
