# Sourced by the K studies (bench/land2015_bulk.sh, bench/phantom_bulk.sh).
# bulk_problem FILE K_MPa STAGE [LINE...]: writes a static problem with problem 2's material
# (isotropic Guccione, C = 10 kPa), the base (tag 4) fixed and the cavity on tag 1, with the
# nodal-pressure solid at bulk modulus K and its element share held at K_e = 5 kPa (C/2, the
# benchmark input's value at K = 10 MPa), so that only the nodal constraint changes with K.
# STAGE is the one load stage; LINEs are appended (probes). Prints the element fraction.
# ELEMENT=quadratic: the quadratic cells with a mean dilatation instead (no element share;
# prints "-").
# Sourcing it also sets bin (the built tools, from $root) and work (a scratch folder removed
# on exit).
bin="$root/build/tools"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

bulk_problem() {
  local file=$1 K=$2 stage=$3 fraction
  shift 3
  fraction=$(awk "BEGIN{print 5e-3 / $K}")
  [ "${ELEMENT:-linear}" = quadratic ] && fraction=-
  {
    echo "material: {law: guccione, C: 10 kPa, bf: 1, bt: 1, bfs: 1}"
    if [ "$fraction" = - ]; then
      printf 'volume: {treatment: element, K: %s MPa}\nelement: quadratic\n' "$K"
    else
      echo "volume: {treatment: nodal, K: $K MPa, element_fraction: $fraction}"
    fi
    printf 'fixed: [4]\ncavity: 1\nstages:\n  - %s\n' "$stage"
    for line in "$@"; do echo "$line"; done
  } > "$file"
  echo "$fraction"
}
