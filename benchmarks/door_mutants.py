# Copyright 2026 The guidance_nodes authors
# SPDX-License-Identifier: Apache-2.0
"""
Mutation run of the door checks.

Does a door test fail when one check is removed?

Each mutant of the table (door_mutant_table.py) names a module of guidance_nodes/doors/, an exact
snippet of it and the replacement that removes or disables ONE check of the door pipeline (a
refusal made to pass, a threshold made vacuous). For each mutant the repository's tracked files are
copied to a temporary folder (the worktree is never touched), the mutant is applied there and the
door tests run from the copy; a mutant is killed when at least one test fails (or errors, or the
run times out). The baseline (no mutant) runs first and must pass.

    PYTHONPATH=$PWD /work/main/.venv/bin/python benchmarks/door_mutants.py           # every mutant
    ... benchmarks/door_mutants.py --list                                            # the table
    ... benchmarks/door_mutants.py --only verify.same_as_wall --only wall.in_front   # some of them

A snippet found other than exactly once in its module is refused (the table no longer fits the
code): the run stops before it starts. Prints one row per mutant (killed, by which tests) and
which mutants each test kills.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

from door_mutant_table import Mutant  # the table, beside this script
from door_mutant_table import MUTANTS

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = 'guidance_nodes/doors'
# The door tests (unit tests of every stage, the detector on rendered rooms and the bundled door
# bags, the door scoring); not the whole-graph tests.
TEST_PATHS = ('test/guidance_nodes/doors', 'test/guidance_nodes/scoring/test_doors.py',
              'test/guidance_nodes/scoring/test_door_table.py')
TIMEOUT_S = 600.0


@dataclass(frozen=True)
class Outcome:
    status: str              # 'passed', 'killed' or 'timeout'
    failed: tuple[str, ...]  # the tests that failed or errored (file::test)
    seconds: float


def refused_mutants(root: Path, mutants: tuple[Mutant, ...]) -> list[str]:
    """Why mutants do not fit the code (snippet found other than once, no change, duplicate id)."""
    out, ids = [], set()
    for m in mutants:
        count = (root / PACKAGE / m.module).read_text().count(m.old)
        if count != 1:
            out.append(f'{m.id}: snippet found {count} times in {m.module}')
        if m.old == m.new:
            out.append(f'{m.id}: replacement equals the snippet')
        if m.id in ids:
            out.append(f'{m.id}: duplicate id')
        ids.add(m.id)
    return out


def copy_tracked(root: Path, dest: Path) -> None:
    """Copy the repository's tracked files (as they are in the worktree) to dest."""
    listed = subprocess.run(['git', '-C', str(root), 'ls-files', '-z'], check=True,
                            capture_output=True).stdout
    for name in filter(None, listed.decode().split('\0')):
        src = root / name
        if not src.is_file():          # deleted in the worktree, or a submodule
            continue
        target = dest / name
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, target)


def apply(mutant: Mutant, copy: Path) -> None:
    """
    Write the mutant into the copy's module as a new file.

    The copy shares nothing with the worktree.
    """
    path = copy / PACKAGE / mutant.module
    text = path.read_text()
    if text.count(mutant.old) != 1:
        raise SystemExit(f'{mutant.id}: snippet not found exactly once in {path}')
    path.unlink()
    path.write_text(text.replace(mutant.old, mutant.new))


def _failed_tests(report: Path) -> tuple[str, ...]:
    """file::test of every test case with a failure or an error in a JUnit XML report."""
    if not report.exists():
        return ()
    out = []
    for case in ET.parse(report).getroot().iter('testcase'):
        if case.find('failure') is not None or case.find('error') is not None:
            module = case.get('classname', '').split('.')[-1]
            out.append(f"{module}::{case.get('name', '')}")
    return tuple(dict.fromkeys(out))


def run_tests(copy: Path, python: str, timeout_s: float) -> Outcome:
    """Run the door tests from the copy, first on the path; return every failing test."""
    report = copy / 'mutant_report.xml'
    cmd = [python, '-m', 'pytest', '-q', '-p', 'no:cacheprovider', '-p', 'no:randomly',
           '--no-header', '-rN',
           f'--junitxml={report}', *TEST_PATHS]
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE='1')
    t0 = time.monotonic()
    proc = subprocess.Popen(cmd, cwd=copy, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        output, _ = proc.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)     # pytest and whatever it started, nothing else
        proc.communicate()
        return Outcome('timeout', ('(timeout)',), time.monotonic() - t0)
    seconds = time.monotonic() - t0
    failed = _failed_tests(report)
    if proc.returncode == 0:
        return Outcome('passed', (), seconds)
    if not failed:                              # collection or usage error: show why
        failed = (
            f'(pytest exit {proc.returncode}: {output.decode(errors="replace").strip()[-300:]})',
        )
    return Outcome('killed', failed, seconds)


def run_one(root: Path, mutant: Mutant | None, python: str, timeout_s: float) -> Outcome:
    """Copy, mutate (None: the baseline), test, remove the copy."""
    with tempfile.TemporaryDirectory(prefix='door_mutant_') as tmp:
        copy = Path(tmp) / 'repo'
        copy_tracked(root, copy)
        if mutant is not None:
            apply(mutant, copy)
        return run_tests(copy, python, timeout_s)


def print_table(results: list[tuple[Mutant, Outcome]]) -> None:
    print('\n| mutant | module | removes | killed | killed by |')
    print('|---|---|---|---|---|')
    for m, r in results:
        killed = 'yes' if r.status != 'passed' else '**no**'
        print(f"| {m.id} | {m.module} | {m.removes} | {killed} | {', '.join(r.failed) or '-'} |")
    by_test: dict[str, list[str]] = {}
    for m, r in results:
        for test in r.failed:
            by_test.setdefault(test, []).append(m.id)
    print('\n| test | mutants it kills |')
    print('|---|---|')
    for test in sorted(by_test, key=lambda t: (-len(by_test[t]), t)):
        print(f"| {test} | {len(by_test[test])}: {', '.join(by_test[test])} |")
    killed = sum(r.status != 'passed' for _m, r in results)
    survivors = [m.id for m, r in results if r.status == 'passed']
    print(f'\n{len(results)} mutants, {killed} killed, {len(survivors)} survived'
          + (f': {", ".join(survivors)}' if survivors else ''))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--list', action='store_true', help='list the mutants and exit')
    parser.add_argument('--only', action='append', default=[], metavar='ID',
                        help='run this mutant (repeatable)')
    parser.add_argument('--timeout', type=float, default=TIMEOUT_S, help='seconds per test run')
    parser.add_argument('--python', default=sys.executable,
                        help='the interpreter that runs pytest')
    args = parser.parse_args(argv)
    refused = refused_mutants(ROOT, MUTANTS)
    if refused:
        print('refused mutants (the table no longer fits the code):\n  ' + '\n  '.join(refused),
              file=sys.stderr)
        return 2
    if args.list:
        for m in MUTANTS:
            print(f'{m.id:32s} {m.module:16s} {m.removes}')
        return 0
    unknown = set(args.only) - {m.id for m in MUTANTS}
    if unknown:
        print(f'unknown mutant ids: {", ".join(sorted(unknown))}', file=sys.stderr)
        return 2
    chosen = [m for m in MUTANTS if not args.only or m.id in args.only]
    baseline = run_one(ROOT, None, args.python, args.timeout)
    print(f'baseline: {baseline.status} in {baseline.seconds:.0f} s', flush=True)
    if baseline.status != 'passed':
        print('the door tests fail without a mutant: ' + ', '.join(baseline.failed),
              file=sys.stderr)
        return 1
    results = []
    for k, m in enumerate(chosen, 1):
        outcome = run_one(ROOT, m, args.python, args.timeout)
        results.append((m, outcome))
        print(f'[{k}/{len(chosen)}] {m.id}: {outcome.status} in {outcome.seconds:.0f} s'
              f"{' by ' + ', '.join(outcome.failed) if outcome.failed else ''}", flush=True)
    print_table(results)
    return 0


if __name__ == '__main__':
    sys.exit(main())
