# The benchmark scene of sim_bench.sh and engine_ab.sh (sourced): a dense sheared state of N
# grains, prepared once and cached, and the run of about 4e7 particle-steps from it at I = 0.1.
# bench_arguments DEFAULT_SIZES [BUILD] [WORK] [N...] sets build, work (created) and sizes, the
# benchmarks' common arguments (root must be set).
bench_arguments() {
  local defaults=$1
  shift
  build=${1:-$root/build}
  work=${2:-$root/build/bench}
  shift $(( $# > 2 ? 2 : $# )) || true
  sizes=("$@")
  # shellcheck disable=SC2206
  [ ${#sizes[@]} -gt 0 ] || sizes=($defaults)
  mkdir -p "$work"
}
# bench_scene SIM N WORK sets prep (the state's archive), steps and strain (of that run).
bench_scene() {
  local sim=$1 n=$2 work=$3 dt
  prep=$work/prep$n.h5
  [ -e "$prep" ] || "$sim" -N "$n" --strain 1.2 --pressure-damping 10 --initial-solid-fraction 0.5 \
    --frame-every 0.6 -q -o "$prep"
  steps=$(( 40000000 / n ))
  # strain = steps x shear rate x dt; dt from the prepared run's parameters
  dt=$(/usr/bin/python3 -c "import h5py; print(h5py.File('$prep')['parameters'].attrs['time_step_absolute'].decode())")
  strain=$(/usr/bin/python3 -c "print($steps * 0.1 * $dt)")
}
