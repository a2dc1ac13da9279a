#!/usr/bin/env python3
"""Runs every test of the workspace and prints one closing line ``N passed, M failed``.

Called by ``./rosshaun test`` inside the built workspace's environment. What it runs:

* unit tests: pytest in every ``src/**/test/unit/`` folder, every ``firmware/*/test/`` folder and
  the workspace's own ``test/`` folder, one pytest process per folder (no roscore);
* integration tests: every ``src/**/test/*.test`` file with rostest (each starts its own master
  on a free port).

JUnit XML for each goes under the results folder (default ``results/``). Exits 1 when any test
failed or errored, or when no test ran at all.
"""
import argparse
import glob
import os
import signal
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PYTHON = "/usr/bin/python3"


def unit_dirs(root):
    dirs = sorted(glob.glob(os.path.join(root, "src", "**", "test", "unit"), recursive=True))
    dirs += sorted(d for d in glob.glob(os.path.join(root, "firmware", "*", "test")) if os.path.isdir(d))
    if os.path.isdir(os.path.join(root, "test")):
        dirs.append(os.path.join(root, "test"))
    return dirs


def rostest_files(root):
    return sorted(glob.glob(os.path.join(root, "src", "**", "test", "*.test"), recursive=True))


def count(xml_paths):
    """(passed, failed, skipped) over the <testcase> elements of JUnit files."""
    passed = failed = skipped = 0
    for path in xml_paths:
        try:
            tree = ET.parse(path)
        except (ET.ParseError, OSError):
            failed += 1
            continue
        for case in tree.iter("testcase"):
            tags = {child.tag for child in case}
            if tags & {"failure", "error"}:
                failed += 1
            elif "skipped" in tags:
                skipped += 1
            else:
                passed += 1
    return passed, failed, skipped


def rel(path):
    return os.path.relpath(path, ROOT)


def run(cmd, log_path, timeout, env=None, shutdown_grace=30.0):
    """Run one suite. On timeout it gets SIGINT first: rostest then shuts down the nodes it
    launched (each in a session of its own, so killing rostest alone would leave them running
    and loading the machine for the suites after it), and SIGKILL only after shutdown_grace."""
    start = time.monotonic()
    with open(log_path, "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT, env=env)
        try:
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            log.write(f"\n*** timed out after {timeout} s\n")
            log.flush()
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=shutdown_grace)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            code = -1
    return code, time.monotonic() - start


def tail(path, lines=80):
    with open(path, errors="replace") as f:
        return "".join(f.readlines()[-lines:])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", default=os.path.join(ROOT, "results"), help="folder for JUnit XML and logs")
    parser.add_argument("--unit-only", action="store_true", help="skip the rostest integration tests")
    parser.add_argument("--integration-only", action="store_true", help="skip the pytest unit tests")
    parser.add_argument("-k", dest="pattern", default="", help="only run suites whose path contains this text")
    parser.add_argument("--timeout", type=float, default=1200.0, help="time limit per suite [s]")
    args = parser.parse_args(argv)

    results = os.path.abspath(args.results)
    os.makedirs(results, exist_ok=True)
    env = dict(os.environ)
    env.setdefault("ROS_LOG_DIR", os.path.join(results, "ros_log"))
    env["PYTHONDONTWRITEBYTECODE"] = "1"

    suites = []  # (name, command, junit files glob, log)
    if not args.integration_only:
        for d in unit_dirs(ROOT):
            name = rel(d)
            slug = name.replace(os.sep, "_")
            xml = os.path.join(results, "unit", slug + ".xml")
            cmd = [PYTHON, "-m", "pytest", d, "-q", "-p", "no:cacheprovider", "--import-mode=importlib",
                   f"--junitxml={xml}", "-o", "junit_family=xunit1"]
            suites.append((name, cmd, [xml]))
    if not args.unit_only:
        for f in rostest_files(ROOT):
            name = rel(f)
            slug = name.replace(os.sep, "_")
            base = os.path.join(results, "rostest", slug)
            cmd = ["rostest", f"--results-base-dir={base}", f]
            # rosunit-*.xml hold the test nodes' own cases; rostest-*.xml one case per test node, which
            # fails when a node crashed before writing its own results.
            suites.append((name, cmd, [os.path.join(base, "**", "rosunit-*.xml"), os.path.join(base, "**", "rostest-*.xml")]))
    suites = [s for s in suites if args.pattern in s[0]]

    total_passed = total_failed = total_skipped = 0
    os.makedirs(os.path.join(results, "logs"), exist_ok=True)
    for name, cmd, xml_globs in suites:
        log = os.path.join(results, "logs", name.replace(os.sep, "_") + ".log")
        for pattern in xml_globs:
            for old in glob.glob(pattern, recursive=True):
                os.remove(old)
        code, seconds = run(cmd, log, args.timeout, env)
        found = [glob.glob(pattern, recursive=True) for pattern in xml_globs]
        passed, failed, skipped = count(found[0])
        if len(found) > 1:  # rostest: add node-level failures the nodes' own files do not show
            _, node_failed, _ = count(found[1])
            failed += max(0, node_failed - failed)
        if code != 0 and failed == 0 and not (code == 5 and passed == 0):
            failed += 1  # the runner failed without a failing test case: a crash, a timeout, a bad launch file
        status = "ok  " if failed == 0 else "FAIL"
        print(f"{status} {name}: {passed} passed, {failed} failed, {skipped} skipped ({seconds:.0f} s)", flush=True)
        if failed:
            print(f"---- {rel(log)} (last lines) ----\n{tail(log)}----", flush=True)
        total_passed += passed
        total_failed += failed
        total_skipped += skipped

    print(f"{total_passed} passed, {total_failed} failed" + (f", {total_skipped} skipped" if total_skipped else ""))
    if total_passed == 0 and total_failed == 0:
        print("no test ran", file=sys.stderr)
        return 1
    return 1 if total_failed else 0


if __name__ == "__main__":
    sys.exit(main())
