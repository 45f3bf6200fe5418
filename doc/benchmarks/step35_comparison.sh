#!/bin/bash
# Side-by-side run of deal.II's step-35 (serial projection solver, the tutorial's own DFG-like
# channel nsbench2.inp at Re 100, 3 refinements, Q2/Q1, dt = 5e-3) and valvefsi on the same mesh,
# Reynolds number, time step and elements, on this machine in one run. step-35 is built from the
# Debian package libdeal.ii-doc in a temporary directory (nothing of it is kept in the repository).
# Usage: doc/benchmarks/step35_comparison.sh [build directory of valvefsi] [number of steps]
#        [paths: comma-separated implicit (Oseen matrix per step, GMRES + ILU) and/or explicit
#        (IMEX convection, constant operator, CG + Jacobi, matrix-free right-hand sides);
#        default both] [explicit time step divisor: the explicit path runs with dt = 5e-3 / N to
#        the same end time, default 4: at 5e-3 its CFL number at the cylinder reaches 1.4 in the
#        impulsive start and the run stops at the CFL check]
set -e
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
steps=${2:-400}
paths=${3:-implicit,explicit}
divisor=${4:-4}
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

write_scene() {
cat > $work/valvefsi_$1.prm <<PRM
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
    set time step = $3
    set end time = $end_time
    set convection = $1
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
    set momentum preconditioner = $2
  end
  subsection monitors
    set interval = 100000
  end
end
PRM
}
write_scene implicit ilu 5e-3
write_scene explicit jacobi $(python3 -c "print(5e-3 / $divisor)")

echo "step-35 (serial), $steps steps:"
start=$(date +%s.%N)
(cd $work && ./step-35 > step35.log 2>&1)
end=$(date +%s.%N)
t35=$(python3 -c "print(f'{$end - $start:.2f}')")
cells35=$(grep -m1 "Number of active cells" $work/step35.log | sed 's/.*: //')
echo "  wall $t35 s, $cells35 cells"
declare -A tv
for path in ${paths//,/ }; do
  for np in 1 2; do
    start=$(date +%s.%N)
    mpirun -np $np --oversubscribe $build/valvefsi $work/valvefsi_$path.prm \
      > $work/valvefsi_${path}_$np.log 2>&1
    end=$(date +%s.%N)
    tv[$path$np]=$(python3 -c "print(f'{$end - $start:.2f}')")
    echo "valvefsi $path, $np MPI rank(s): wall ${tv[$path$np]} s"
  done
done
first=${paths%%,*}
dofs=$(grep "DoFs" $work/valvefsi_${first}_1.log | sed 's/.*: //')
cells=$(grep "mesh:" $work/valvefsi_${first}_1.log | sed "s/.*, //; s/ cells//")
echo
echo "nsbench2.inp, 3 refinements, Re 100, t = 0..$end_time ($steps steps of 5e-3; the explicit path"
echo "$divisor times as many), Q2/Q1 ($dofs), whole runs"
echo "(setup, all steps, no field output), $(date -u +%Y-%m-%d), $(nproc --all) cores:"
echo
echo "| code | MPI ranks | cells | wall [s] | per 5e-3 of simulated time [ms] | speed-up vs step-35 |"
echo "|---|---|---|---|---|---|"
echo "| step-35 (deal.II 9.4 tutorial) | 1 | $cells35 | $t35 | $(python3 -c "print(f'{1000*$t35/$steps:.1f}')") | 1 |"
for path in ${paths//,/ }; do
  for np in 1 2; do
    t=${tv[$path$np]}
    python3 -c "print(f'| valvefsi, $path convection | $np | $cells | {$t:.1f} | {1000*$t/$steps:.1f} | {$t35/$t:.2f} |')"
  done
done
echo
echo "logs in $work"
