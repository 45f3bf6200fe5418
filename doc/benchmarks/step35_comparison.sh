#!/bin/bash
# Side-by-side run of deal.II's step-35 (serial projection solver, the tutorial's own DFG-like
# channel nsbench2.inp at Re 100, 3 refinements, Q2/Q1, dt = 5e-3) and valvefsi on the same mesh,
# Reynolds number, time step and elements, on this machine in one run. step-35 is built from the
# Debian package libdeal.ii-doc in a temporary directory (nothing of it is kept in the repository).
# Usage: doc/benchmarks/step35_comparison.sh [build directory of valvefsi] [number of steps]
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
steps=${2:-400}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
src=/usr/share/doc/libdeal.ii-doc/examples/step-35
if [ ! -f $src/step-35.cc ]; then
  apt-get install -y libdeal.ii-doc > /dev/null
fi
work=$(mktemp -d /tmp/step35.XXXX)
cp $src/step-35.cc $src/CMakeLists.txt $src/nsbench2.inp $work/
end_time=$(python3 -c "print($steps * 5e-3)")
sed -e "s/set final_time   = 10./set final_time   = $end_time/" \
    -e "s/set output_interval = 50/set output_interval = 1000000/" \
    $src/parameter-file.prm > $work/parameter-file.prm
(cd $work && cmake -DCMAKE_BUILD_TYPE=Release . > /dev/null && make -j2 > /dev/null)

scene=$work/valvefsi_nsbench2.prm
cat > $scene <<PRM
set dimension = 2
set problem = fluid
set output directory = $work/valvefsi_output
subsection fluid
  set kinematic viscosity = 0.01
  subsection mesh
    set type = file
    set file = $work/nsbench2.inp
    set initial refinement = 3
  end
  subsection time stepping
    set time step = 5e-3
    set end time = $end_time
  end
  subsection boundary conditions
    set no slip = 1, 4
    set traction free = 3
    subsection velocity 1
      set boundary ids = 2
      set function = 4*1.5*y*(4.1-y)/4.1^2; 0
    end
  end
  subsection linear solvers
    set momentum tolerance = 1e-8
    set pressure tolerance = 1e-8
  end
  subsection monitors
    set interval = 100000
  end
end
PRM

echo "step-35 (serial), $steps steps:"
start=$(date +%s.%N)
(cd $work && ./step-35 > step35.log 2>&1)
end=$(date +%s.%N)
t35=$(python3 -c "print(f'{$end - $start:.2f}')")
cells35=$(grep -m1 "Number of active cells" $work/step35.log | sed 's/.*: //')
echo "  wall $t35 s, $cells35 cells"
declare -A tv
for np in 1 2; do
  start=$(date +%s.%N)
  mpirun -np $np --oversubscribe $build/valvefsi $scene > $work/valvefsi_$np.log 2>&1
  end=$(date +%s.%N)
  tv[$np]=$(python3 -c "print(f'{$end - $start:.2f}')")
  echo "valvefsi, $np MPI rank(s): wall ${tv[$np]} s"
done
dofs=$(grep "DoFs" $work/valvefsi_1.log | sed 's/.*: //')
cells=$(grep "mesh:" $work/valvefsi_1.log | sed "s/.*, //; s/ cells//")
echo
echo "nsbench2.inp, 3 refinements, Re 100, dt = 5e-3, $steps steps, Q2/Q1 ($dofs), whole runs"
echo "(setup, all steps, no field output), $(date -u +%Y-%m-%d), $(nproc --all) cores:"
echo
echo "| code | MPI ranks | cells | wall [s] | per step [ms] | speed-up vs step-35 |"
echo "|---|---|---|---|---|---|"
python3 - "$t35" "${tv[1]}" "${tv[2]}" "$steps" "$cells35" "$cells" <<'PY'
import sys
t35, t1, t2 = map(float, sys.argv[1:4]); steps = int(sys.argv[4])
print(f"| step-35 (deal.II 9.4 tutorial) | 1 | {sys.argv[5]} | {t35:.1f} | {1000*t35/steps:.1f} | 1 |")
print(f"| valvefsi | 1 | {sys.argv[6]} | {t1:.1f} | {1000*t1/steps:.1f} | {t35/t1:.2f} |")
print(f"| valvefsi | 2 | {sys.argv[6]} | {t2:.1f} | {1000*t2/steps:.1f} | {t35/t2:.2f} |")
PY
echo
echo "logs in $work"
