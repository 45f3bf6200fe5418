"""Reading a run directory of valvefsi for the benchmark scripts of doc/benchmarks/.

read_monitor(directory): monitor.csv as a dict column name -> list of floats (nan for empty
cells); wall_time(directory): the last 'wall time ... s' of the run's screen log (log.txt, or
run.log as written by the study scripts), None if there is none.
"""
import csv
import math
import os
import re


def read_monitor(directory):
    with open(os.path.join(directory, 'monitor.csv')) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith('#')))
    if not rows:
        raise SystemExit(directory + '/monitor.csv has no rows')
    return {k: [float(r[k]) if r[k] not in ('', 'nan') else math.nan for r in rows]
            for k in rows[0]}


def wall_time(directory):
    for name in ('log.txt', 'run.log'):
        try:
            with open(os.path.join(directory, name)) as f:
                text = f.read()
        except OSError:
            continue
        m = re.findall(r'wall time ([0-9.e+]+) s', text)
        if m:
            return float(m[-1])
    # summary.txt of the run: 'wall time <seconds>'
    try:
        with open(os.path.join(directory, 'summary.txt')) as f:
            m = re.findall(r'^wall time ([0-9.e+]+)', f.read(), re.M)
        if m:
            return float(m[-1])
    except OSError:
        pass
    return None
