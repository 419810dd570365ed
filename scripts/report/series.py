"""Reading numbers off a run's series rows (its loading stage, a column, a value at a strain norm,
a running median) and writing them in the report's tables (relative differences, significant
digits, percentages, durations).
"""
import math
import statistics


def loading(rows):
    """Rows of the loading (the last stage), strains from its start."""
    last = max(r["stage"] for r in rows)
    return [r for r in rows if r["stage"] == last]


def at(rows, strain, col):
    for a, b in zip(rows, rows[1:]):
        if a["eps_norm"] <= strain <= b["eps_norm"] and b["eps_norm"] > a["eps_norm"]:
            t = (strain - a["eps_norm"]) / (b["eps_norm"] - a["eps_norm"])
            return a[col] + t * (b[col] - a[col])
    return None


def col(rows, name, scale=1.0):
    return [scale * r.get(name, math.nan) for r in rows]


def rel(ours, paper):
    return (ours - paper) / paper if paper else math.nan


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{v:.{digits}g}"


def pct(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "–"
    return f"{100 * v:+.1f} %"


def duration(seconds):
    return f"{seconds / 3600:.2f} h ({seconds:.0f} s)"


def smooth(values, width=7):
    out = []
    for k in range(len(values)):
        w = [v for v in values[max(0, k - width // 2):k + width // 2 + 1] if not math.isnan(v)]
        out.append(statistics.median(w) if w else math.nan)
    return out
