#!/usr/bin/env bash
# Robustness of gaitopt's solver vs CasADi + IPOPT from the same perturbed
# starts of the default two-phase crutch-gait guess.
#
#   benches/robustness.sh [--starts 20] [--seed 2026] [--nodes 10]
#                         [--transcription hermite-simpson|trapezoidal]
#                         [--gaitopt-bin PATH] [--skip-gaitopt]
#
# 1. gaitopt: `cargo run --release -p crutch-model --example robustness`
#    draws the starts (written to ..._starts.json by --emit-starts), solves
#    each cold on one mesh and prints JSON lines -> ..._gaitopt.jsonl
# 2. IPOPT: `benches/casadi_crutch.py --starts ..._starts.json` solves the
#    same starts -> ..._ipopt.jsonl
# 3. prints a side-by-side table and both summary lines.
# Files: benches/results/robustness_<seed>_<nodes>_<transcription>_{starts.json,gaitopt.jsonl,ipopt.jsonl}
#
# --gaitopt-bin PATH runs an already built example binary instead of
# `cargo run` (e.g. target/release/examples/robustness); --skip-gaitopt keeps
# the existing ..._gaitopt.jsonl and ..._starts.json (only IPOPT is rerun).
# The CasADi venv benches/.venv is created from benches/requirements.txt if
# it does not exist.
set -euo pipefail

STARTS=20
SEED=2026
NODES=10
TRANS=hermite-simpson
BIN=""
SKIP_GAITOPT=0
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
    case "$1" in
        --starts) STARTS="$2"; shift 2 ;;
        --seed) SEED="$2"; shift 2 ;;
        --nodes) NODES="$2"; shift 2 ;;
        --transcription) TRANS="$2"; shift 2 ;;
        --gaitopt-bin) BIN="$2"; shift 2 ;;
        --skip-gaitopt) SKIP_GAITOPT=1; shift ;;
        -h|--help) usage; exit 0 ;;
        *) echo "robustness.sh: unknown argument $1" >&2; usage >&2; exit 2 ;;
    esac
done
case "$TRANS" in
    hermite-simpson|trapezoidal) ;;
    *) echo "robustness.sh: --transcription $TRANS: expected hermite-simpson or trapezoidal" >&2; exit 2 ;;
esac

ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
RES=benches/results
mkdir -p "$RES"
BASE="$RES/robustness_${SEED}_${NODES}_${TRANS}"
STARTS_FILE="${BASE}_starts.json"
OURS="${BASE}_gaitopt.jsonl"
IPOPT="${BASE}_ipopt.jsonl"

PY=benches/.venv/bin/python
if [ ! -x "$PY" ]; then
    echo "creating benches/.venv (casadi, numpy from benches/requirements.txt)" >&2
    python3 -m venv benches/.venv
    benches/.venv/bin/pip install -q -r benches/requirements.txt
fi

ARGS=(--starts "$STARTS" --seed "$SEED" --nodes "$NODES" --transcription "$TRANS" --json
      --emit-starts "$STARTS_FILE")
if [ "$SKIP_GAITOPT" = 1 ]; then
    for f in "$STARTS_FILE" "$OURS"; do
        [ -f "$f" ] || { echo "robustness.sh: --skip-gaitopt: $f missing" >&2; exit 2; }
    done
    echo "gaitopt: reusing $OURS" >&2
else
    echo "gaitopt: $STARTS starts, seed $SEED, $NODES intervals, $TRANS" >&2
    if [ -n "$BIN" ]; then
        "$BIN" "${ARGS[@]}" > "$OURS.tmp"
    else
        cargo run --release -p crutch-model --example robustness -- "${ARGS[@]}" > "$OURS.tmp"
    fi
    mv "$OURS.tmp" "$OURS"
fi

echo "IPOPT: the same starts (benches/casadi_crutch.py --starts)" >&2
LOG="$(mktemp)"
if ! "$PY" benches/casadi_crutch.py --starts "$STARTS_FILE" --nodes "$NODES" --transcription "$TRANS" \
        --seed "$SEED" > "$IPOPT.tmp" 2> "$LOG"; then
    cat "$LOG" >&2; rm -f "$LOG"; exit 1
fi
rm -f "$LOG"
mv "$IPOPT.tmp" "$IPOPT"

python3 - "$OURS" "$IPOPT" <<'EOF'
import json
import sys


def load(path):
    rows, summary = {}, None
    for line in open(path):
        line = line.strip()
        if not line.startswith("{"):
            continue
        r = json.loads(line)
        if "start" in r and "starts" not in r:
            rows[r["start"]] = r
        elif "starts" in r:
            summary = r
    return rows, summary


ours, so = load(sys.argv[1])
ipo, si = load(sys.argv[2])
short = {"default_optimum": "default", "other_optimum": "other", "failed": "FAILED"}


def cell(r):
    if r is None:
        return f"{'-':22} {'':>11} {'':>5} {'':7}"
    return (f"{r['status'][:22]:22} {r['objective']:11.4f} {r['iterations']:5d} "
            f"{short.get(r['class'], r['class']):7}")


print(f"{'':6} {'gaitopt':^47} | {'IPOPT':^47}")
print(f"{'start':>5}  {'status':22} {'J':>11} {'iter':>5} {'class':7} | {'status':22} {'J':>11} {'iter':>5} {'class':7}")
for k in sorted(set(ours) | set(ipo)):
    print(f"{k:5d}  {cell(ours.get(k))} | {cell(ipo.get(k))}")
keys = ["starts", "success", "default_optimum", "other_optimum", "failed", "default_objective"]
for name, s, rows in (("gaitopt", so, ours), ("IPOPT  ", si, ipo)):
    if s is None:
        print(f"{name} summary: missing")
        continue
    its = [r["iterations"] for r in rows.values()]
    rng = f", iterations {min(its)}-{max(its)}" if its else ""
    print(f"{name} summary: " + ", ".join(f"{k} {s[k]}" for k in keys if k in s) + rng)
both = [k for k in ours if k in ipo]


def same(a, b):
    fa, fb = a["class"] == "failed", b["class"] == "failed"
    return (fa and fb) or (not fa and not fb and abs(a["objective"] - b["objective"]) < 1e-4 * abs(b["objective"]))


agree = sum(same(ours[k], ipo[k]) for k in both)
print(f"same outcome (both J within 1e-4 relative, or both failed) on {agree} of {len(both)} starts")
if so and si:
    j0o, j0i = so["default_objective"], si["default_objective"]
    print(f"unperturbed J0: gaitopt {j0o:.6f}, IPOPT {j0i:.6f} (relative difference {abs(j0o - j0i) / abs(j0i):.1e}; "
          "each tool's classes are relative to its own J0)")
print("\n".join(json.dumps(s) for s in (so, si) if s))
EOF
echo "wrote $OURS, $IPOPT (starts: $STARTS_FILE)" >&2
