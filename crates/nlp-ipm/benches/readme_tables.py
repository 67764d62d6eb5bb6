#!/usr/bin/env python3
"""Regenerate the result tables of docs/studies/nlp-ipm-benchmarks.md (between the
<!-- name --> ... <!-- /name --> markers) from fresh runs:

  - the HS tests (4 option variants) via `cargo test --release -p nlp-ipm --test hs`,
  - IPOPT's iteration counts from benches/ipopt_hs_variants.json (ipopt_hs_extra.py --all),
  - the Van der Pol benchmark JSON lines of `cargo bench -p nlp-ipm --bench large`
    and IPOPT's ipopt_vdp.json (with its timing split).

Usage: python3 crates/nlp-ipm/benches/readme_tables.py BENCH.jsonl IPOPT_DIR
(CARGO_TARGET_DIR is passed through to cargo.)
"""
import json, os, re, subprocess, sys

HERE = os.path.dirname(os.path.abspath(__file__))
CRATE = os.path.dirname(HERE)
TESTS = {
    "monotone": "hs_problems_solve_to_published_optimum",
    "adaptive": "hs_problems_solve_with_adaptive_mu",
    "probing": "hs_problems_solve_with_adaptive_mu_probing",
    "noscale": "hs_problems_solve_without_nlp_scaling",
}


def run_tests():
    out = {}
    for label, test in TESTS.items():
        p = subprocess.run(["cargo", "test", "--release", "-q", "-p", "nlp-ipm", "--test", "hs", test,
                            "--", "--nocapture", "--exact"], capture_output=True, text=True, cwd=CRATE)
        rows = {}
        for line in p.stdout.splitlines():
            t = line.split()
            if len(t) >= 9 and re.fullmatch(r"HS\d{3}U?", t[0]):
                rows[t[0]] = dict(n=t[1], m=t[2], cls=t[3], status=t[4], it=int(t[5]),
                                  f=float(t[6]), target=float(t[7]), verdict=" ".join(t[8:]))
        out[label] = rows
    return out


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def hs_table(ours, ipopt):
    ip = {k: {r[0]: r for r in v} for k, v in ipopt.items()}
    lines = ["| problem | n | m | class | status | iter | IPOPT iter | iter (adaptive) | IPOPT iter (adaptive) | f | target f |",
             "|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for name, r in ours["monotone"].items():
        a = ours["adaptive"].get(name)
        im = ip["monotone"].get(name)
        ia = ip["adaptive"].get(name)
        cls = r["cls"].replace("*", " (degenerate)")
        lines.append(f"| {name} | {r['n']} | {r['m']} | {cls} | {r['status']} | {r['it']} | "
                     f"{im[2] if im else '-'} | {a['it'] if a else '-'} | {ia[2] if ia else '-'} | "
                     f"{r['f']:.10g} | {r['target']:.10g} |")
    summary = []
    for label in TESTS:
        tot_o = tot_i = 0
        diff, big, failed = [], [], []
        for name, r in ours[label].items():
            if r["verdict"] != "ok":
                failed.append(name)
            i = ip[label].get(name)
            if not i:
                continue
            tot_o += r["it"]
            tot_i += i[2]
            if r["it"] != i[2]:
                diff.append(f"{name} {r['it']}/{i[2]}")
            if r["it"] / max(i[2], 1) > 1.2:
                big.append(name)
        summary.append(f"- {label}: {tot_o} vs {tot_i} iterations (nlp-ipm/IPOPT) over the "
                       f"{len(ip[label])} problems; above a ratio of 1.2: {', '.join(big) or 'none'}; "
                       f"differing: {', '.join(diff) or 'none'}; failing the test: {', '.join(failed) or 'none'}")
    return "\n".join(lines) + "\n\n" + "\n".join(summary)


def vdp_table(jsonl, ipdir):
    rows = [json.loads(l) for l in open(jsonl) if '"vdp_N' in l]
    ipv = {r["N"]: r for r in json.load(open(os.path.join(ipdir, "ipopt_vdp.json")))}
    lines = ["| N | n | m | status | iter (IPOPT) | wall s (IPOPT) | ms/iter (IPOPT) | ms/iter ratio | CPU s (IPOPT) | eval s (IPOPT) | factor + solve + symbolic s (IPOPT KKT) | rest s (IPOPT) | load |",
             "|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        N = int(r["problem"].split("N")[1])
        q = ipv.get(N, {})
        it = q.get("iter_count")
        tot = q.get("t_wall_total")
        per = tot / it if (tot and it) else None
        kkt = q.get("ipopt_timing", {}).get("pd_system_solver_total_wall_s")
        ev = q.get("t_eval_s")
        rest = tot - ev - kkt if None not in (tot, ev, kkt) else None
        lin = r["factorization_s"] + r["solve_s"] + r["symbolic_s"]
        lines.append(
            f"| {N} | {r['n']} | {r['m']} | {r['status']} | {r['iterations']} ({fmt(it, 'd')}) | "
            f"{r['total_s']:.3f} ({fmt(tot, '.3f')}) | {1e3 * r['per_iter_s']:.2f} ({fmt(per and 1e3 * per, '.2f')}) | "
            f"{fmt(per and r['per_iter_s'] / per, '.2f')} | {fmt(r.get('cpu_s'), '.2f')} ({fmt(q.get('t_proc_total'), '.2f')}) | "
            f"{r['evaluation_s']:.4f} ({fmt(ev, '.4f')}) | {r['factorization_s']:.3f} + {r['solve_s']:.3f} + "
            f"{r['symbolic_s']:.3f} = {lin:.3f} ({fmt(kkt, '.3f')}) | {r['rest_s']:.3f} ({fmt(rest, '.3f')}) | "
            f"{fmt(r.get('loadavg_1min'), '.1f')} |")
    return "\n".join(lines)


# The tables live in the study page, not in the crate README.
TARGET = os.path.join(CRATE, "..", "..", "docs", "studies", "nlp-ipm-benchmarks.md")


def replace(text, name, body):
    pat = re.compile(rf"(<!-- {name} -->\n)(?:.*?\n)?(<!-- /{name} -->)", re.S)
    if not pat.search(text):
        sys.exit(f"marker {name} not found in {TARGET}")
    return pat.sub(lambda m: m.group(1) + body + "\n" + m.group(2), text)


def main():
    jsonl, ipdir = sys.argv[1], sys.argv[2]
    ipopt = json.load(open(os.path.join(HERE, "ipopt_hs_variants.json")))
    ours = run_tests()
    path = TARGET
    text = open(path).read()
    text = replace(text, "hs-table", hs_table(ours, ipopt))
    text = replace(text, "vdp-table", vdp_table(jsonl, ipdir))
    open(path, "w").write(text)
    print("updated", path)


if __name__ == "__main__":
    main()
