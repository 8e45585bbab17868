#!/usr/bin/env python3
"""Writes an SVG for data_input: the square [0, 100]^2 with K square holes on a grid, each hole
optionally holding a square island (--islands), as one evenodd <path>.

    bench/svg_holes.py K [--islands] > out/holes.svg
"""
import argparse
import math
import sys


def square(x, y, half):
    return f"M {x - half:.6g} {y - half:.6g} L {x + half:.6g} {y - half:.6g} L {x + half:.6g} {y + half:.6g} L {x - half:.6g} {y + half:.6g} Z"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("holes", type=int, help="the number of holes K (laid on a ceil(sqrt(K)) grid)")
    parser.add_argument("--islands", action="store_true", help="put a square island inside each hole")
    args = parser.parse_args()
    if args.holes < 0:
        parser.error("the number of holes must be >= 0")
    side = 100.0
    per_row = max(1, math.ceil(math.sqrt(args.holes)))
    pitch = side / per_row
    parts = [square(side / 2, side / 2, side / 2)]
    for k in range(args.holes):
        x = (k % per_row + 0.5) * pitch
        y = (k // per_row + 0.5) * pitch
        parts.append(square(x, y, 0.3 * pitch))
        if args.islands:
            parts.append(square(x, y, 0.1 * pitch))
    sys.stdout.write('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100" width="100mm" height="100mm">\n'
                     f'<path fill-rule="evenodd" d="{" ".join(parts)}"/>\n</svg>\n')


if __name__ == "__main__":
    main()
