"""The paper's numeric E5 / E6 figures against our runs with the faithful profile, the `paper`
profile (issue 20, sim/profiles.cpp) and the shipped defaults, side by side, each with its
verdict: "inside our interval" when the paper's figure lies in our 95 % Wilson interval, else
how far (percentage points) it lies below or above it. A set's profile is the `--profile` it
was flown with (load.profile_of_dir): "faithful" (or no invocation.json), "paper", or none
given (the shipped defaults). E6 sets are matched on their recorded Agile weights (w_face 10),
E5 gap sets on their recorded Standard w_head; a figure stated for both w_head (or for every
configuration) pools the matching sets."""

from common import wilson
from facts import e6_candidates, e6_match, gap_passes
from load import is_faithful, recorded

PAPER_PROFILE = "paper"
# The three columns: which sets each holds, by their recorded profile.
COLUMNS = [is_faithful, lambda p: p == PAPER_PROFILE, lambda p: p == ""]

# (experiment, what, the paper's figure as printed, its value in %, how to find our sets)
E6_FIGURES = [
    ("E6 Agile mode", "off-centre: success, w_clear 1, w_head 30", "72.2 %", 72.2, (True, 1, 30)),
    ("E6 Agile mode", "off-centre: success, w_clear 1, w_head 0", "79.3 %", 79.3, (True, 1, 0)),
    ("E6 Agile mode", "off-centre: success, w_clear 5 (w_head 0 and 30)", "0 %", 0.0, (True, 5, None)),
    ("E6 Agile mode", "centred: success, w_clear 1, w_head 0", "41.4 %", 41.4, (False, 1, 0)),
    ("E6 Agile mode", "centred: success, w_clear 2 (w_head 0 and 30)", "failure (0 %)", 0.0, (False, 2, None)),
    ("E6 Agile mode", "centred: success, w_clear 5 (w_head 0 and 30)", "failure (0 %)", 0.0, (False, 5, None)),
]
# (what, the paper's figure, its value in %, which gap (1: 45 deg, 2: 90 deg), w_heads)
GAP_FIGURES = [
    ("45 deg gap passed, every w_head (30, 10, 5)", "all configurations (100 %)", 100.0, 1, (30, 10, 5)),
    ("90 deg gap passed, w_head 30", "halts before it (0 %)", 0.0, 2, (30,)),
    ("90 deg gap passed, w_head 10 and 5", "passes (100 %)", 100.0, 2, (10, 5)),
]


def verdict(succ, n, paper_pct):
    lo, hi = wilson(succ, n)
    p = paper_pct / 100.0
    if lo - 1e-12 <= p <= hi + 1e-12:
        return "inside our interval"
    return f"{100 * (lo - p if p < lo else p - hi):.1f} pp {'below' if p < lo else 'above'} our interval"


def cell(succ, n, paper_pct):
    if n == 0:
        return "not run"
    lo, hi = wilson(succ, n)
    return f"{succ}/{n}, {100.0 * succ / n:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]: {verdict(succ, n, paper_pct)}"


def _head_of(t):
    h = recorded(t, "planner", "weights", "standard", "head")
    return int(h) if isinstance(h, (int, float)) else None


def profile_rows(res):
    """[(experiment, what, paper, ours faithful, ours `paper` profile, ours shipped defaults)]; []
    when no set was flown with the `paper` profile."""
    cands = e6_candidates(res)
    gaps = res.experiment_sets("e5", obstacle="gaps")
    if not any(c["profile"] == PAPER_PROFILE for c in cands) and not any(t.get("profile") == PAPER_PROFILE for t in gaps):
        return []
    rows = []
    for exp, what, paper, pct, (off, clear, head) in E6_FIGURES:
        cells = []
        for member in COLUMNS:
            found = [c for c in e6_match(cands, off, clear, head) if member(c["profile"])]
            if head is not None:
                found = found[:1]
            else:  # one set per w_head
                by_head = {}
                for c in found:
                    by_head.setdefault(c["head"], c)
                found = list(by_head.values())
            cells.append(cell(sum(c["succ"] for c in found), sum(c["n"] for c in found), pct))
        rows.append((exp, what, paper, *cells))
    for what, paper, pct, which, heads in GAP_FIGURES:
        cells = []
        for member in COLUMNS:
            k = n = 0
            for t in gaps:
                if not member(t.get("profile")) or _head_of(t) not in heads:
                    continue
                n1, n2, m = gap_passes(t)
                k += n1 if which == 1 else n2
                n += m
            cells.append(cell(k, n, pct))
        rows.append(("E5 slot gaps", what, paper, *cells))
    return rows
