#!/usr/bin/env python3
"""Fails if a ctest test of the build tree has no test tier, or more than one.

usage: check_tiers.py CTEST BUILD_DIR TIER [TIER ...]
The tiers are the labels of cmake/McqOptions.cmake (MCQ_TEST_TIERS); a test
may carry other labels beside its tier.
"""
import json
import subprocess
import sys


def main(argv):
    if len(argv) < 4:
        print(__doc__)
        return 2
    ctest, build_dir, tiers = argv[1], argv[2], set(argv[3:])
    out = subprocess.run([ctest, "--test-dir", build_dir, "--show-only=json-v1"],
                         check=True, capture_output=True, text=True).stdout
    tests = json.loads(out)["tests"]
    bad = []
    counts = {t: 0 for t in sorted(tiers)}
    for test in tests:
        labels = []
        for prop in test.get("properties", []):
            if prop["name"] == "LABELS":
                labels = prop["value"]
        own = [label for label in labels if label in tiers]
        if len(own) != 1:
            bad.append(f"{test['name']}: labels {labels}")
        else:
            counts[own[0]] += 1
    print(f"{len(tests)} tests: " + ", ".join(f"{n} {t}" for t, n in counts.items()))
    if not tests:
        print("no tests found in " + build_dir)
        return 1
    if bad:
        print(f"{len(bad)} tests without exactly one tier of {sorted(tiers)}:")
        for line in bad:
            print("  " + line)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
