"""Reads heartcal's .vtu files in the verification scripts (numpy only)."""
import re
import struct
import zlib

import numpy as np


def read_vtu(path, point_arrays=()):
    """Points (mm), tetrahedra and the named point arrays of a VTK XML file with
    zlib-compressed appended data, as heartcal writes them (meshio 5.0 stops at their
    FieldData)."""
    raw = open(path, "rb").read()
    head, _, rest = raw.partition(b'<AppendedData encoding="raw">')
    data = rest[rest.index(b"_") + 1:]
    header = "<Q" if b'header_type="UInt64"' in head else "<I"
    hsize = struct.calcsize(header)
    text = head.decode()

    def array(name, dtype):
        tag = re.search(r'<DataArray[^>]*Name="%s"[^>]*>' % name, text).group(0)
        off = int(re.search(r'offset="(\d+)"', tag).group(1))
        nblocks = struct.unpack_from(header, data, off)[0]
        sizes = struct.unpack_from(header[0] + header[1] * (3 + nblocks), data, off)[3:]
        pos, out = off + hsize * (3 + nblocks), b""
        for n in sizes:
            out += zlib.decompress(data[pos:pos + n])
            pos += n
        return np.frombuffer(out, dtype=dtype)

    points = array("Points", np.float64).reshape(-1, 3)
    cells = array("connectivity", np.int64).reshape(-1, 4)
    if 'Name="length_unit"' not in text:
        raise SystemExit(path + ": no length_unit")
    return points, cells, [array(n, np.float64).reshape(len(points), -1) for n in point_arrays]
