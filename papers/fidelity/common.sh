# The prologue the fidelity scripts source (engines.sh, ground_contacts.sh): they run from the
# clone's root, with ADAM (default build/adam), OUT (default papers/fidelity/results, made if
# missing) and CHAMPIONS, the committed champions (one list for the fidelity scripts).
set -eu
cd "$(dirname "$0")/../.."
ADAM=${ADAM:-build/adam}
OUT=${OUT:-papers/fidelity/results}
mkdir -p "$OUT"
CHAMPIONS=$(cat papers/fidelity/champions.txt)
