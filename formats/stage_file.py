"""Reads an offsetmesh stage file in either encoding (formats/README.md, "Binary encoding").

    import sys; sys.path.insert(0, "formats"); import stage_file
    grid = stage_file.load("W/grid.json")        # dict; bulk arrays as numpy arrays
    grid["nodes"].shape                           # (n, 2), float64; triangles int32 (m, 3)

Text files give the arrays as numpy arrays too (as_numpy=True, the default) or as the plain
lists json.load returns (as_numpy=False); with as_numpy=False binary files give plain lists too,
decoded with the standard library alone (no numpy needed).
"""
import array
import json
import sys

MARKER = b"\0raw-le\n"
DTYPES = {"f64": "<f8", "i32": "<i4", "i64": "<i8"}
ARRAY_CODES = {"f64": "d", "i32": "i", "i64": "q"}  # the array module's codes of the same sizes
BULK_KEYS = {"nodes", "triangles", "triangle_material", "triangle_region", "boundary_edges", "h", "T",
             "grad", "origin", "layer", "boundary_ids", "points", "spacing", "holes", "fixed_points",
             "fixed_nodes"}


def _decode(value, block, path, where, as_numpy):
    shape = tuple(value["shape"])
    offset, nbytes = value["offset"], value["bytes"]
    if offset < 0 or offset + nbytes > len(block):
        raise ValueError(f"{path}: {where}: offset {offset} + {nbytes} bytes run past the block")
    if as_numpy:
        import numpy as np
        a = np.frombuffer(block, dtype=DTYPES[value["dtype"]], count=nbytes // int(DTYPES[value["dtype"]][-1]),
                          offset=offset)
        return a.reshape(shape)
    a = array.array(ARRAY_CODES[value["dtype"]])
    a.frombytes(bytes(block[offset:offset + nbytes]))
    if sys.byteorder != "little":
        a.byteswap()
    values = a.tolist()
    if len(shape) == 2:
        w = shape[1]
        return [values[i:i + w] for i in range(0, len(values), w)]
    return values


def _resolve(value, block, path, where, as_numpy=True):
    if isinstance(value, dict):
        if "encoding" in value and where != "binary_block":
            if value["encoding"] != "raw-le" or value.get("dtype") not in DTYPES:
                raise ValueError(f"{path}: {where}: unsupported reference {value}")
            return _decode(value, block, path, where, as_numpy)
        return {k: _resolve(v, block, path, f"{where}.{k}" if where else k, as_numpy) for k, v in value.items()}
    if isinstance(value, list):
        return [_resolve(v, block, path, f"{where}[{i}]", as_numpy) for i, v in enumerate(value)]
    return value


def _to_numpy(value, key=None):
    if isinstance(value, dict):
        return {k: _to_numpy(v, k) for k, v in value.items()}
    if isinstance(value, list):
        if key in BULK_KEYS:
            import numpy as np
            return np.asarray(value)
        return [_to_numpy(v) for v in value]
    return value


def load(path, as_numpy=True):
    with open(path, "rb") as f:
        data = f.read()
    at = data.find(b"\0")
    if at < 0:
        doc = json.loads(data.decode("utf-8"))
        return _to_numpy(doc) if as_numpy else doc
    if data[at:at + len(MARKER)] != MARKER:
        raise ValueError(f"{path}: byte {at}: a NUL byte that does not start the raw-le marker")
    doc = json.loads(data[:at].decode("utf-8"))
    block = memoryview(data)[at + len(MARKER):]
    if doc.get("binary_block", {}).get("bytes") != len(block):
        raise ValueError(f"{path}: binary_block.bytes does not match the block ({len(block)} bytes)")
    resolved = _resolve(doc, block, path, "", as_numpy)
    return _to_numpy(resolved) if as_numpy else resolved
