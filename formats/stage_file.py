"""Reads an offsetmesh stage file in either encoding (formats/README.md, "Binary encoding").

    import sys; sys.path.insert(0, "formats"); import stage_file
    grid = stage_file.load("W/grid.json")        # dict; bulk arrays as numpy arrays
    grid["nodes"].shape                           # (n, 2), float64; triangles int32 (m, 3)

Text files give the arrays as numpy arrays too (as_numpy=True, the default) or as the plain
lists json.load returns (as_numpy=False, text files only).
"""
import json

import numpy as np

MARKER = b"\0raw-le\n"
DTYPES = {"f64": "<f8", "i32": "<i4", "i64": "<i8"}
BULK_KEYS = {"nodes", "triangles", "triangle_material", "triangle_region", "boundary_edges", "h", "T",
             "grad", "origin", "layer", "boundary_ids", "points", "spacing", "holes", "fixed_points",
             "fixed_nodes"}


def _resolve(value, block, path, where):
    if isinstance(value, dict):
        if "encoding" in value and where != "binary_block":
            if value["encoding"] != "raw-le" or value.get("dtype") not in DTYPES:
                raise ValueError(f"{path}: {where}: unsupported reference {value}")
            shape = tuple(value["shape"])
            offset, nbytes = value["offset"], value["bytes"]
            if offset < 0 or offset + nbytes > len(block):
                raise ValueError(f"{path}: {where}: offset {offset} + {nbytes} bytes run past the block")
            a = np.frombuffer(block, dtype=DTYPES[value["dtype"]], count=nbytes // int(DTYPES[value["dtype"]][-1]),
                              offset=offset)
            return a.reshape(shape)
        return {k: _resolve(v, block, path, f"{where}.{k}" if where else k) for k, v in value.items()}
    if isinstance(value, list):
        return [_resolve(v, block, path, f"{where}[{i}]") for i, v in enumerate(value)]
    return value


def _to_numpy(value, key=None):
    if isinstance(value, dict):
        return {k: _to_numpy(v, k) for k, v in value.items()}
    if isinstance(value, list):
        if key in BULK_KEYS:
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
    return _to_numpy(_resolve(doc, block, path, ""))
