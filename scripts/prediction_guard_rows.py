#!/usr/bin/env python3
"""The rows of a calibration as a guard table of tests/calibration/prediction_guard_test.cpp.

  python3 scripts/prediction_guard_rows.py out/predict/calibration.json            # held-out rows
  python3 scripts/prediction_guard_rows.py --fitted out/calibrate_dem_reference/calibration.json
                                                                                   # fitted, then held-out
A row whose model run failed (no value) is guarded at an error of 1 (a failed prediction).
"""
import json
import sys

GRAVITY_TEXT = {1 / 3: "1.0 / 3", 1.0: "1.0", 5.0: "5.0", 10.0: "10.0", 1 / 6: "1.0 / 6", 15.0: "15.0"}


def gravity_text(N):
    for value, text in GRAVITY_TEXT.items():
        if abs(value - N) < 1e-9:
            return text
    return repr(N)


def main(path, fitted):
    doc = json.load(open(path))
    rows = (doc["fitted"] if fitted else []) + doc["validation"]
    for row in rows:
        err = 1.0 if row["rel_error"] is None else row["rel_error"]
        print('    {"%s", %s, "%s", %.4f},' % (row["quantity"], gravity_text(row["N"]), row["published"], err))


if __name__ == "__main__":
    args = sys.argv[1:]
    fitted = "--fitted" in args
    args = [a for a in args if a != "--fitted"]
    if len(args) != 1:
        sys.exit(__doc__)
    main(args[0], fitted)
