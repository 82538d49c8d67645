# ruff: noqa
# fmt: off
# A verbatim copy of ../shared/nl-cases/check.py below these three lines (test_dev_cases.py checks it still is).
#!/usr/bin/env python3
"""Score answers against the NL routing cases.  Pure standard library.

usage: python3 check.py CASES.jsonl ANSWERS.jsonl [-v]

ANSWERS.jsonl: one object per line
  {"id": ..., "outcome": "solved" | "error" | "clarify", "routes": [[label, ...], ...]}
Missing answers count as failures.  See README.md for the rules.
"""
import json
import math
import sys
from collections import defaultdict

R_EARTH = 6371.0
TOL = 0.01          # answer cost may be at most 1% above optimal_cost
EPS = 1e-6


def haversine(a, b):
    la1, lo1, la2, lo2 = map(math.radians, (a["lat"], a["lon"], b["lat"], b["lon"]))
    h = math.sin((la2 - la1) / 2) ** 2 + math.cos(la1) * math.cos(la2) * math.sin((lo2 - lo1) / 2) ** 2
    return 2 * R_EARTH * math.asin(math.sqrt(min(1.0, h)))


def make_dist(case):
    loc = {l["label"]: l for l in case["locations"]}
    if case["metric"] == "euclidean":
        return lambda a, b: math.hypot(loc[a]["x"] - loc[b]["x"], loc[a]["y"] - loc[b]["y"])
    return lambda a, b: haversine(loc[a], loc[b])


def evaluate_routes(case, routes):
    """Return (ok, cost, message).  Checks feasibility against case['expect']."""
    ex = case["expect"]
    d = make_dist(case)
    known = {l["label"] for l in case["locations"]}
    stops = list(ex["stops"])
    optional = dict(ex.get("optional_stops") or {})
    if not isinstance(routes, list) or not all(isinstance(r, list) for r in routes):
        return False, None, "routes must be a list of lists"
    # labels match as the user wrote them, ignoring case and surrounding or repeated white space
    def norm(name):  # case, spacing and a leading "the" do not distinguish labels
        key = " ".join(str(name).split()).casefold()
        return key[4:] if key.startswith("the ") else key

    canon = {norm(lab): lab for lab in known}
    for lab, alts in (case.get("aliases") or {}).items():  # other names the text gives the same place
        for alt in alts:
            canon.setdefault(norm(alt), lab)
    routes = [[canon.get(norm(x), str(x)) for x in r] for r in routes]
    k = ex["num_routes"]
    if k is None:
        starts = [ex["route_starts"][0]] * len(routes)
        ends = [ex["route_ends"][0]] * len(routes)
        if ex.get("max_routes") is not None and sum(1 for r in routes if r) > ex["max_routes"]:
            pass  # checked after normalisation
    else:
        starts, ends = list(ex["route_starts"]), list(ex["route_ends"])
        if len(routes) > k:
            return False, None, "%d routes given, %d expected" % (len(routes), k)
        if len(routes) < k:
            if not ex["allow_empty_routes"] or ex["route_order_matters"]:
                return False, None, "%d routes given, %d expected" % (len(routes), k)
            routes = routes + [[] for _ in range(k - len(routes))]
    # normalise: strip the route's own start/end labels
    norm = []
    for r, s, e in zip(routes, starts, ends):
        r = list(r)
        if r and r[0] == s:
            r = r[1:]
        if e is not None and r and r[-1] == e:
            r = r[:-1]
        norm.append(r)
    seen = defaultdict(int)
    for r in norm:
        for x in r:
            if x not in known:
                return False, None, "unknown label %r" % x
            if x not in stops and x not in optional:
                return False, None, "label %r is not a stop (depot in the middle of a route?)" % x
            seen[x] += 1
    for x in stops:
        if seen[x] != 1:
            return False, None, "stop %r visited %d times" % (x, seen[x])
    for x in optional:
        if seen[x] > 1:
            return False, None, "optional stop %r visited %d times" % (x, seen[x])
    nonempty = [r for r in norm if r]
    if k is None:
        if ex.get("max_routes") is not None and len(nonempty) > ex["max_routes"]:
            return False, None, "%d routes used, at most %d allowed" % (len(nonempty), ex["max_routes"])
    elif not ex["allow_empty_routes"] and len(nonempty) != len(norm):
        return False, None, "empty route/day not allowed"
    lengths = []
    for i, (r, s, e) in enumerate(zip(norm, starts, ends)):
        if not r and k is None:
            lengths.append(0.0)
            continue
        seq = [s] + r + ([e] if e is not None else [])
        lengths.append(sum(d(a, b) for a, b in zip(seq, seq[1:])))
    if ex.get("max_route_length") is not None:
        for i, ln in enumerate(lengths):
            if ln > ex["max_route_length"] + EPS:
                return False, None, "route %d length %.4f > max %.4f" % (i + 1, ln, ex["max_route_length"])
    if ex.get("capacity") is not None:
        for i, r in enumerate(norm):
            q = sum(ex["demands"].get(x, 0) for x in r)
            if q > ex["capacity"] + EPS:
                return False, None, "route %d load %s > capacity %s" % (i + 1, q, ex["capacity"])
    tm = ex.get("time")
    if tm:
        for i, (r, s, e) in enumerate(zip(norm, starts, ends)):
            if not r:
                continue
            t = tm["start_min"]
            prev = s
            for x in r:
                t += d(prev, x) / tm["speed"] * 60.0
                w = tm["windows_min"].get(x)
                if w is not None:
                    t = max(t, w[0])
                    if t > w[1] + EPS:
                        return False, None, "route %d: service at %s starts at %.2f min > window end %s" % (i + 1, x, t, w[1])
                t += tm.get("service_min", {}).get(x, 0)
                prev = x
            if e is not None:
                t += d(prev, e) / tm["speed"] * 60.0
                if tm.get("depot_close_min") is not None and t > tm["depot_close_min"] + EPS:
                    return False, None, "route %d returns at %.2f min > %s" % (i + 1, t, tm["depot_close_min"])
    where = {}
    for i, r in enumerate(norm):
        for j, x in enumerate(r):
            where[x] = (i, j)
    for a, b in ex.get("precedence") or []:
        if a in where and b in where and not where[a] < where[b]:
            return False, None, "precedence %s before %s violated" % (a, b)
    for x, day in (ex.get("fixed_assignments") or {}).items():
        if where.get(x, (None,))[0] != day - 1:
            return False, None, "%s must be on route/day %d" % (x, day)
    if ex["objective"] == "max_route_length":
        cost = max(lengths) if lengths else 0.0
    else:
        cost = sum(lengths) + sum(p for x, p in optional.items() if seen[x] == 0)
    return True, cost, "ok"


def score_case(case, ans):
    ex = case["expect"]
    want = ex.get("outcome", "solved")
    got = (ans or {}).get("outcome")
    if ans is None:
        return False, "no answer"
    if want in ("error", "clarify"):
        acc = [want] + list(ex.get("also_accept") or [])
        return (got in acc), "outcome %r, expected %s" % (got, "/".join(acc))
    if got != "solved":
        return False, "outcome %r, expected solved" % got
    ok, cost, msg = evaluate_routes(case, ans.get("routes") or [])
    if not ok:
        return False, "infeasible: " + msg
    opt = case.get("optimal_cost")
    if opt is None:
        return True, "feasible (no reference cost)"
    if cost <= opt * (1 + TOL) + EPS:
        return True, "cost %.4f vs optimal %.4f" % (cost, opt)
    return False, "cost %.4f is %.2f%% above optimal %.4f" % (cost, 100 * (cost / opt - 1) if opt else float("inf"), opt)


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        sys.exit(2)
    cases = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
    answers = {}
    for l in open(sys.argv[2]):
        if l.strip():
            a = json.loads(l)
            answers[a.get("id")] = a
    verbose = "-v" in sys.argv
    per = defaultdict(lambda: [0, 0])
    npass = nfail = 0
    for c in cases:
        ok, msg = score_case(c, answers.get(c["id"]))
        per[c["category"]][0 if ok else 1] += 1
        if ok:
            npass += 1
        else:
            nfail += 1
        if verbose or not ok:
            print("%-28s %s  %s" % (c["id"], "PASS" if ok else "FAIL", msg))
    print()
    for cat in sorted(per):
        p, f = per[cat]
        print("%-28s %3d/%-3d  %5.1f%%" % (cat, p, p + f, 100.0 * p / (p + f)))
    print("%d passed, %d failed" % (npass, nfail))


if __name__ == "__main__":
    main()
