#!/usr/bin/env python3
"""Compares two sweep stores row by row: every column but the timings and the worker.
Usage: compare_stores.py A/sweep.db B/sweep.db  -> prints 'identical: N rows' or the differences (exit 1)."""
import sqlite3
import sys

COLUMNS = "idx, status, inputs, outputs, message, lcokit_version, case_hash"


def rows(path):
    c = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    return c.execute(f"SELECT {COLUMNS} FROM points ORDER BY idx").fetchall()


a, b = rows(sys.argv[1]), rows(sys.argv[2])
if a == b:
    print(f"identical: {len(a)} rows ({COLUMNS})")
    sys.exit(0)
print(f"DIFFERENT: {len(a)} rows against {len(b)}")
for x, y in zip(a, b):
    if x != y:
        print("  ", x[0], "differs")
sys.exit(1)
