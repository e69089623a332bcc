#!/usr/bin/env bash
# kerf beside LAMMPS on the same dense packing, one core, interleaved.
#
# LAMMPS (Debian's `lmp`, pair_style body/rounded/polygon, the 2D body example's constants)
# and kerf-bench's BM_DenseSquares run the brick-bond stack of equal squares that
# kerf-dense-squares-data writes (engine/cases/dense_squares.h: periodic in x, between two
# fixed walls, every face pressed by 1 % of the side, three contacts per square), at each
# size in turn, round after round, pinned to the same core. Prints body-steps per second of
# each, their ratio (kerf / LAMMPS), the medians over the rounds, and what each code saw of
# the packing (kerf's contacts per body, LAMMPS' neighbours per body).
#
# usage: tests/bench/peer_lammps.sh [--build DIR] [--sizes "32 128 512"] [--rounds 3]
#                                   [--body-steps 2e6] [--core 0] [--smoke]
#   --build       a build directory with bin/kerf-bench and bin/kerf-dense-squares-data
#                 (default: build/release)
#   --body-steps  per LAMMPS run: its steps are this over the body count
#   --smoke       one round at 32 bodies, a few thousand body-steps: that both run and agree
#                 on the packing (CI), not a measurement
# Needs `lmp` (Debian package lammps) and taskset (util-linux).
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build="$root/build/release"
sizes="32 128 512"
rounds=3
body_steps=2e6
core=0
kerf_min_time=2
smoke=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --build) build=$2; shift 2 ;;
    --sizes) sizes=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --body-steps) body_steps=$2; shift 2 ;;
    --core) core=$2; shift 2 ;;
    --smoke) smoke=1; shift ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "peer_lammps.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
if [[ $smoke == 1 ]]; then sizes=32; rounds=1; body_steps=6400; kerf_min_time=0.05; fi

for tool in lmp taskset; do
  command -v "$tool" >/dev/null || { echo "peer_lammps.sh: '$tool' not found (apt install lammps util-linux)" >&2; exit 2; }
done
for bin in kerf-bench kerf-dense-squares-data; do
  [[ -x $build/bin/$bin ]] || { echo "peer_lammps.sh: $build/bin/$bin not built (cmake --build --preset release)" >&2; exit 2; }
done

work=$(mktemp -d -t peer_lammps.XXXXXX)
trap '[[ -n ${KEEP:-} ]] || rm -rf "$work"' EXIT

# The example's input (examples/body/in.wall2d) with the stack's fixed walls in place of its
# barostat: fix nve/body, the stack pressed by its walls as kerf's is.
lammps_input() {  # $1 data file, $2 height, $3 steps
  cat <<EOF
units       lj
dimension   2
atom_style  body rounded/polygon 1 6
atom_modify map array
read_data   $1
change_box  all boundary p f p
velocity    all create 0.01 980411 dist gaussian mom yes rot yes
pair_style  body/rounded/polygon 0.1 0.1 0.1 0.5 0.5
pair_coeff  * * 100 2
comm_modify vel yes
neighbor    0.5 bin
neigh_modify every 1 delay 0 check yes
timestep    0.001
fix         1 all nve/body
fix         2 all enforce2d
fix         3 all wall/body/polygon 2000 50 50 yplane 0.0 $2
thermo_style custom step ke pe press
thermo      $3
run         $3
EOF
}

# One LAMMPS run: prints "body_steps_per_second neighbours_per_body pressure".
run_lammps() {  # $1 bodies
  local n=$1 data="$work/data.$1" steps height
  steps=$(awk -v b="$body_steps" -v n="$n" 'BEGIN { s = int(b / n); print (s < 100 ? 100 : s) }')
  height=$(awk '/ylo yhi/ { print $2 }' "$data")
  lammps_input "$data" "$height" "$steps" > "$work/in.$n"
  (cd "$work" && taskset -c "$core" lmp -in "in.$n" -log "log.$n" -screen none)
  awk -v n="$n" '
    /^Loop time of/ { loop = $4; steps = $9 }
    /^ *Step / { thermo = 1; next }
    thermo && /^ *[0-9]/ { press = $4 }
    /^Loop time/ { thermo = 0 }
    /^Ave neighs\/atom/ { neigh = $4 }
    END { printf "%.6g %.3g %.4g\n", steps * n / loop, neigh, press }' "$work/log.$n"
}

# One kerf run: prints "body_steps_per_second contacts_per_body".
run_kerf() {  # $1 bodies
  taskset -c "$core" "$build/bin/kerf-bench" --benchmark_filter="^BM_DenseSquares/$1\$" \
    --benchmark_min_time="$kerf_min_time" --benchmark_format=json 2>/dev/null |
    awk -F'[:,]' '/"body_steps_per_second"/ { r = $2 } /"contacts_per_body"/ { c = $2 }
                  END { printf "%.6g %.3g\n", r, c }'
}

cpu=$(awk -F': ' '/^model name/ { print $2; exit }' /proc/cpuinfo)
echo "peer_lammps: core $core of $(nproc) ($cpu); LAMMPS $(lmp -h | awk -F' - ' '/^Large-scale/ { print $2 " " $3; exit }')"
for n in $sizes; do "$build/bin/kerf-dense-squares-data" "$n" > "$work/data.$n"; done

printf '%-6s %-5s %16s %16s %8s %14s %16s\n' round bodies lammps_bsps kerf_bsps ratio kerf_contacts lammps_neighbours
: > "$work/rows"
for ((r = 1; r <= rounds; ++r)); do
  for n in $sizes; do
    read -r l_rate l_neigh l_press < <(run_lammps "$n")
    read -r k_rate k_contacts < <(run_kerf "$n")
    ratio=$(awk -v k="$k_rate" -v l="$l_rate" 'BEGIN { printf "%.2f", k / l }')
    printf '%-6s %-5s %16.0f %16.0f %8s %14s %16s\n' "$r" "$n" "$l_rate" "$k_rate" "$ratio" "$k_contacts" "$l_neigh"
    echo "$n $l_rate $k_rate $ratio $k_contacts $l_neigh $l_press" >> "$work/rows"
    # A stack that came apart in LAMMPS (no pressure left) is not the packing kerf ran.
    awk -v p="$l_press" -v n="$n" 'BEGIN { if (!(p > 0)) { print "peer_lammps.sh: LAMMPS stack of " n " has pressure " p " <= 0: not jammed" > "/dev/stderr"; exit 1 } }'
    awk -v c="$k_contacts" -v n="$n" 'BEGIN { if (c < 2.9) { print "peer_lammps.sh: kerf stack of " n " has " c " contacts per body < 2.9" > "/dev/stderr"; exit 1 } }'
  done
done

echo "median over $rounds round(s), body-steps per second, single thread:"
printf '%-6s %16s %16s %8s\n' bodies lammps kerf kerf/lammps
for n in $sizes; do
  awk -v n="$n" '$1 == n { l[++k] = $2; q[k] = $3; x[k] = $4 }
    function median(a, m,   i, j, t) { for (i = 1; i <= m; ++i) for (j = i + 1; j <= m; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
      return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2 }
    END { printf "%-6s %16.0f %16.0f %8.2f\n", n, median(l, k), median(q, k), median(x, k) }' "$work/rows"
done
