#!/bin/bash
# Shell solver speed against a reference commit (default 713ac48, the state measured in issue 24),
# both built Release on this machine and run one after the other in this script: per scene the
# steps, Newton iterations, wall time and time per Newton iteration of each, and the split
# assembly / factorisation / solve that the current build prints in summary.txt.
# The reference is built from `git archive` into /tmp/valvefsi-<commit> (kept: a second run
# reuses it; the first build takes about 25 minutes on 2 cores).
# Usage: doc/benchmarks/shell_speed_comparison.sh [build directory] [reference commit] [scenes...]
#   scenes: pullout, cylinder32, roof64, hemisphere, valve100 (default: all)
set -e
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
ref=${2:-713ac48}
shift 2 || shift $#
scenes=${*:-pullout cylinder32 roof64 hemisphere valve100}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
threads=${OMP_NUM_THREADS:-2}
export OMP_NUM_THREADS=$threads

refdir=/tmp/valvefsi-$ref
if [ ! -x $refdir/build/valvefsi ]; then
  echo "building $ref into $refdir (Release) ..."
  rm -rf $refdir && mkdir -p $refdir/src
  git -C "$root" archive "$ref" | tar -x -C $refdir/src
  cmake -S $refdir/src -B $refdir/build -DCMAKE_BUILD_TYPE=Release > $refdir/cmake.log
  cmake --build $refdir/build --target valvefsi -- -j2 > $refdir/build.log
fi

work=$(mktemp -d /tmp/shell_speed.XXXX)
# scene wrappers: include the scene of each build's own parameters/ (their keys differ),
# override resolution or end time
scene() {
  local name=$1 file=$2 body=$3
  cat > $work/$name.prm <<PRM
include @PARAMETERS@/$file
$body
PRM
}
scene pullout shell/pullout_cylinder.prm ""
scene cylinder32 shell/pullout_cylinder.prm "subsection shell
  subsection mesh
    subsection cylinder
      set subdivisions around = 32
      set subdivisions along  = 32
    end
  end
  subsection static solver
    set maximum steps = 40
  end
end"
scene roof64 shell/scordelis_lo_roof.prm "subsection shell
  subsection mesh
    subsection cylinder
      set subdivisions around = 64
      set subdivisions along  = 64
    end
  end
end"
scene hemisphere shell/pinched_hemisphere_nonlinear.prm ""
cp $root/parameters/valve/transvalvular_pressure.csv $work/
scene valve100 valve/bhv_cycle.prm "subsection time integration
  set end time = 0.1
end"

# steps, Newton iterations and wall time from a run's screen output
summarise() {
  local log=$1
  python3 - "$log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
steps = its = 0
for m in re.finditer(r"^\s*step\s+\d+\s.*?newton:\s*(\d+)", text, re.M):
    steps += 1; its += int(m.group(1))
# shell dynamics prints progress lines with accumulated Newton iterations
m = re.findall(r"newton iterations[: =]+(\d+)", text)
if m and steps == 0:
    its = int(m[-1])
m = re.findall(r"steps[: =]+(\d+)", text)
if m and steps == 0:
    steps = int(m[-1])
w = re.findall(r"wall time[: ]+([0-9.e+-]+) s", text)
wall = float(w[-1]) if w else float("nan")
print(f"{steps} {its} {wall}")
PY
}

printf "%-11s %-8s %6s %7s %9s %12s  %s\n" scene build steps newton wall_s ms_per_newton "assembly / factorisation / solve (s)"
for s in $scenes; do
  for b in ref new; do
    exe=$build/valvefsi
    [ $b = ref ] && exe=$refdir/build/valvefsi
    out=$work/out_${s}_$b
    parameters=$root/parameters
    [ $b = ref ] && parameters=$refdir/src/parameters
    sed -e "s|@PARAMETERS@|$parameters|" -e "1a set output directory = $out" $work/$s.prm \
      > $work/${s}_$b.prm
    start=$(date +%s.%N)
    $exe $work/${s}_$b.prm > $work/${s}_$b.log 2>&1 || true
    end=$(date +%s.%N)
    read steps its wall <<< "$(summarise $work/${s}_$b.log)"
    if [ -f $out/summary.txt ]; then
      grep -q "^steps:" $out/summary.txt && steps=$(grep "^steps:" $out/summary.txt | awk '{print $2}')
      grep -q "^newton iterations:" $out/summary.txt &&
        its=$(grep "^newton iterations:" $out/summary.txt | awk '{print $3}')
    fi
    wall=$(python3 -c "print(f'{$end - $start:.1f}')")
    split=$(grep -E "^(assembly|factorisation|solves):" $out/summary.txt 2> /dev/null |
      awk '{printf "%s ", $2}')
    per=$(python3 -c "print(f'{1000 * $wall / max($its, 1):.1f}')")
    printf "%-11s %-8s %6s %7s %9s %12s  %s\n" $s $b "$steps" "$its" "$wall" "$per" "$split"
  done
done
echo "(logs and outputs in $work; $threads OpenMP threads)"
