"""Generate the reference parts of docs/ from the code, so that they cannot drift.

    python tools/gen_docs.py           rewrite the generated sections in place
    python tools/gen_docs.py --check   exit 1 (and name the file) if a generated section is stale

Generated sections sit between ``<!-- BEGIN GENERATED: name -->`` and ``<!-- END GENERATED -->``:
``keys`` in docs/formats.md (every scenario key from the model's field metadata: unit, default, rule)
and ``columns`` and ``statuses`` in docs/outputs.md (every result column from collsim.io.schema, every
status code from the kernel's layout).
"""
from __future__ import annotations

import dataclasses
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from collsim.io.schema import (DECOUPLED_COLUMNS, ENERGY_COLUMNS, PATH_COLUMNS, PENETRATION_COLUMNS,  # noqa: E402
                               TIMESERIES_COLUMNS)
from collsim.kernels import layout as L  # noqa: E402
from collsim.model import (Bow, Collision, DoubleHull, Environment, HullGirder, Layer, Ship, Side, Solver,  # noqa: E402
                           Tank, Waterline)
from collsim.model._fields import _allowed  # noqa: E402
from collsim.model.ship import _BOW_OPTIONAL, BOW_KEYS  # noqa: E402
from collsim.model.side import SIDE_KEYS  # noqa: E402

TABLES = [("[environment]", Environment), ("[striking] and [struck]", Ship), ("[striking.bow]", Bow),
          ("[[striking.bow.waterlines]]", Waterline),
          ("[[striking.tanks]] and [[struck.tanks]]", Tank), ("[struck.side]", Side),
          ("[[struck.side.layers]]", Layer), ("[struck.side.double_hull]", DoubleHull),
          ("[struck.hull_girder]", HullGirder), ("[collision]", Collision), ("[solver]", Solver)]

#: what each status code means (the kernel's STATUS_NAMES are the keys; a new code must be described)
STATUS_TEXT = {
    "ok": "the contact ended and the ships separate",
    "non_finite": "the integration produced a non-finite number (a numerical failure, not a physical outcome)",
    "roll_limit": "a ship rolled beyond `solver.roll_limit`: the linear restoring model no longer holds",
    "bow_overrun": "the side reached a part of the bow that is not described (beyond the bulb's usable length, "
                   "the end of the lines plan, the ship's half-breadth)",
    "max_duration": "`solver.max_duration` was reached during contact, or within `solver.end_dwell` of its end",
    "contact_grid_exceeded": "the contact slid beyond the crush-history grid: raise `solver.contact_slide`",
    "no_contact": "the ships never touched within `solver.max_duration`",
    "sloshing_roof": "the run completed, but the sloshing reached a tank roof: the linear model was outside its range",
    "energy_balance": "the energy balance residual exceeded 0.5 % of the available energy at some step: the "
                      "fixed step did not resolve the case (refine `solver.time_step`); checked before any physical "
                      "status, so a run that blew up and then rolled or overran gets this one",
    "glancing_angle": "not run: at this angle the first contact lies on a part of the bow that is not described (the "
                      "rim of the usable bulb, the end of the lines), so that part would strike first (`validate` and "
                      "`run` warn with the bow's range of angles; a sweep warns once, with the number of its cases at such "
                      "angles)",
}


def _default(f) -> str:
    if f.default is dataclasses.MISSING:
        return "required" if not f.metadata.get("optional") else "—"
    if f.default is None:
        return "—"
    v = f.default
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, tuple):
        return "[" + ", ".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) + "]"
    if isinstance(v, str):
        return f'"{v}"'
    return f"{v:g}" if isinstance(v, float) else str(v)


def keys_section() -> str:
    out = []
    for title, cls in TABLES:
        out += [f"`{title}`", "", "| key | default | allowed |", "|---|---|---|"]
        for f in dataclasses.fields(cls):
            kind = f.metadata.get("kind")
            if kind in ("key", None):
                continue
            if kind == "nested":
                out.append(f"| `{f.name}` | — | a table of its own (below) |")
                continue
            allowed = _allowed(f.metadata).replace("|", "\\|")
            doc = f.metadata.get("doc")
            out.append(f"| `{f.name}` | {_default(f)} | {allowed}{'; ' + doc if doc else ''} |")
        out.append("")
        if cls is Bow:
            out += ["Keys of each shape (the others must be absent; `a|b`: one of the two):", ""]
            for shape, keys in BOW_KEYS.items():
                opt = _BOW_OPTIONAL.get(shape, ())
                out.append(f"- `{shape}`: " + ", ".join(f"`{k}`" for k in keys)
                           + (" (optional: " + ", ".join(f"`{k}`" for k in opt) + ")" if opt else ""))
            out.append("")
        if cls is Side:
            out += ["Keys of each side model:", ""]
            out += [f"- `{model}`: " + ", ".join(f"`{k}`" for k in keys) for model, keys in SIDE_KEYS.items()]
            out.append("")
    return "\n".join(out).rstrip() + "\n"


def _columns(title, rows) -> list[str]:
    out = [title, "", "| column | unit | meaning |", "|---|---|---|"]
    out += [f"| `{r[0]}` | {r[-2]} | {r[-1]} |" for r in rows]
    return out + [""]


def columns_section() -> str:
    out = _columns("`energy` (one row per case)", ENERGY_COLUMNS + DECOUPLED_COLUMNS)
    out += _columns("`penetration` (one row per case)", PENETRATION_COLUMNS + PATH_COLUMNS)
    out += _columns("`timeseries` (single runs, one row per `solver.output_interval` steps)", TIMESERIES_COLUMNS)
    return "\n".join(out).rstrip() + "\n"


def statuses_section() -> str:
    missing = [s for s in L.STATUS_NAMES if s not in STATUS_TEXT]
    if missing:
        raise SystemExit(f"tools/gen_docs.py: describe the status codes {missing} in STATUS_TEXT")
    return "\n".join(["| status | meaning |", "|---|---|"]
                     + [f"| `{s}` | {STATUS_TEXT[s]} |" for s in L.STATUS_NAMES]) + "\n"


SECTIONS = {"docs/formats.md": {"keys": keys_section}, "docs/outputs.md": {"columns": columns_section,
                                                                            "statuses": statuses_section}}


def render(text: str, makers: dict) -> str:
    for name, make in makers.items():
        pat = re.compile(rf"(<!-- BEGIN GENERATED: {name} -->\n).*?(<!-- END GENERATED -->)", re.S)
        if not pat.search(text):
            raise SystemExit(f"tools/gen_docs.py: no generated section '{name}' in the file")
        text = pat.sub(lambda m: m.group(1) + make() + m.group(2), text)
    return text


def main(argv) -> int:
    stale = []
    for rel, makers in SECTIONS.items():
        path = ROOT / rel
        old = path.read_text()
        new = render(old, makers)
        if new != old:
            stale.append(rel)
            if "--check" not in argv:
                path.write_text(new)
    if "--check" in argv and stale:
        print("stale generated documentation (run python tools/gen_docs.py): " + ", ".join(stale))
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
