#!/usr/bin/env python3
"""The demo script's log, byte for byte: helixd --sim-time on config/demo-script.yaml must write
the log whose SHA-256 is in tests/runtime/demo_log.sha256. A change of the controller's numbers,
however small in the ninth decimal, shows here. When a change of behaviour is meant, the new
hash goes into that file with the reason in the commit."""
import argparse
import hashlib
import pathlib
import subprocess
import sys
import tempfile


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--helixd", required=True)
    parser.add_argument("--repo", required=True)
    args = parser.parse_args()
    repo = pathlib.Path(args.repo)
    expected = (repo / "tests/runtime/demo_log.sha256").read_text().split()[0]
    with tempfile.TemporaryDirectory() as scratch:
        log = pathlib.Path(scratch) / "demo.csv"
        run = subprocess.run(
            [args.helixd, "--config", str(repo / "config/helixd.yaml"), "--sim-time",
             "--script", str(repo / "config/demo-script.yaml"), "--ticks", "20000", "--log", str(log)],
            capture_output=True, text=True, timeout=600)
        if run.returncode != 0:
            print(f"helixd exited {run.returncode}:\n{run.stdout}{run.stderr}")
            return 1
        digest = hashlib.sha256(log.read_bytes()).hexdigest()
        rows = log.read_text().count("\n")
    if digest != expected:
        print(f"the demo log changed: sha256 {digest} ({rows} rows), expected {expected}")
        print(run.stdout)
        return 1
    print(f"demo log sha256 {digest} ({rows} rows), as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
