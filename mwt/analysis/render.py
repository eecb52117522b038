"""Render a report: Markdown, one self-contained HTML page, tables as CSV + LaTeX.

A :class:`Document` is a list of blocks (headings, paragraphs, tables,
figures). :meth:`Document.write` writes ``index.md``, ``index.html`` (figures
embedded as data URIs: the page is one file) and, for each table,
``tables/<name>.csv`` (full precision, for scripts and the tests),
``tables/<name>.md`` and ``tables/<name>.tex`` (booktabs). Every number is
printed by :func:`format_column`, so one kind of number looks the same in
every table.
"""

from __future__ import annotations

import base64
import html
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from mwt.analysis.labels import format_seconds, weight_decimals
from mwt.atomic import atomic_write_text

#: Columns holding weights (printed with one number of decimals per table).
_WEIGHTS = re.compile(
    r"^(average|median|best|worst|std|optimum|delaunay|greedy|mean|ga_best|ga_mean|"
    r"aco|ga|sa|hc|weight_value|reference|best_known|Average|Median|Best|Std\. Dev\.)$"
)


def _missing(v: Any) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v)) or v is pd.NA


def format_column(
    name: str,
    values: pd.Series,
    weight_cols: set[str] | None = None,
    decimals: int | None = None,
) -> list[str]:
    """The printed form of a column: weights with the table's decimals, gaps in
    percent with 3 decimals, shares with 1, p-values with 3 significant digits,
    seconds with :func:`format_seconds`, ERT as integers or ``inf``."""
    weight_cols = weight_cols or set()
    if name in weight_cols:
        d = weight_decimals(values.dropna().astype(float)) if decimals is None else decimals
        return ["" if _missing(v) else f"{float(v):,.{d}f}".replace(",", "") for v in values]
    if name.startswith("share") or name.endswith("share_pct") or name == "success_rate_pct":
        return ["" if _missing(v) else f"{float(v):.1f}" for v in values]
    if "_pct_of_" in name:  # a ratio in percent, as Qin et al. print it: 159.19
        return ["" if _missing(v) else f"{float(v):.2f}" for v in values]
    if name.endswith("_pct") or name.startswith("gap"):
        return ["" if _missing(v) else f"{float(v):.3f}" for v in values]
    if name in ("p", "p_holm", "p_value"):
        return ["" if _missing(v) else f"{float(v):.3g}" for v in values]
    if name in ("a12", "cliffs_delta", "success_rate", "mean_rank", "fraction"):
        return ["" if _missing(v) else f"{float(v):.2f}" for v in values]
    if "seconds" in name:
        return [
            "" if _missing(v) else ("inf" if v == math.inf else format_seconds(float(v)))
            for v in values
        ]
    if name.startswith("ert") or name.endswith("evaluations"):
        return [
            "" if _missing(v) else ("inf" if v == math.inf else f"{float(v):.0f}") for v in values
        ]
    out = []
    for v in values:
        if _missing(v):
            out.append("")
        elif isinstance(v, bool):
            out.append(str(int(v)))
        elif isinstance(v, float):
            out.append(f"{v:.0f}" if v.is_integer() else f"{v:.4g}")
        else:
            out.append(str(v))
    return out


@dataclass
class Table:
    """A table of the report: raw data (for the CSV) and how to print it."""

    name: str  # file stem: tables/<name>.csv, .md, .tex
    title: str
    data: pd.DataFrame  # raw values, written to CSV as they are
    caption: str = ""  # what the rows are, the rule that picked them
    columns: dict[str, str] | None = None  # raw column -> printed header (and order)
    notes: list[str] = field(default_factory=list)
    marks: Callable[[pd.DataFrame], pd.Series] | None = None  # rows to flag with *

    def printed(self) -> pd.DataFrame:
        cols = self.columns or {c: c.removeprefix("param.") for c in self.data.columns}
        cols = {k: v for k, v in cols.items() if k in self.data.columns}
        weights = {c for c in cols if _WEIGHTS.match(c) or _WEIGHTS.match(cols[c])}
        weights |= {c for c in cols if c.startswith("weight_") or c.endswith("_weight")}
        # One number of decimals for every weight of the table, decided by the weights
        # themselves (not by a standard deviation, which may be small).
        levels = [self.data[c].dropna() for c in weights if c != "std"]
        values = pd.concat(levels) if levels else pd.Series(dtype=float)
        d = weight_decimals(pd.to_numeric(values, errors="coerce").dropna())
        out = pd.DataFrame(
            {
                cols[c]: format_column(c, self.data[c].reset_index(drop=True), weights, d)
                for c in cols
            }
        )
        if self.marks is not None and len(out):
            flagged = self.marks(self.data).reset_index(drop=True).fillna(False).astype(bool)
            first = out.columns[0]
            out[first] = [f"{v} *" if f else v for v, f in zip(out[first], flagged, strict=True)]
        return out

    def markdown(self) -> str:
        p = self.printed()
        if p.empty:
            return "_(no rows)_\n"
        esc = [str(c).replace("|", "\\|") for c in p.columns]
        lines = ["| " + " | ".join(esc) + " |", "|" + "---|" * len(esc)]
        for row in p.itertuples(index=False):
            lines.append("| " + " | ".join(str(v).replace("|", "\\|") for v in row) + " |")
        return "\n".join(lines) + "\n"

    def latex(self) -> str:
        p = self.printed()
        styler = p.style.hide(axis="index").format(escape="latex")
        styler = styler.format_index(escape="latex", axis=1)
        align = "".join("r" if _numeric(p[c]) else "l" for c in p.columns)
        body = styler.to_latex(hrules=True, column_format=align)
        cap = _latex_escape(self.title)
        return f"% {cap}\n% {_latex_escape(self.caption)}\n{body}"

    def html(self) -> str:
        p = self.printed()
        if p.empty:
            return "<p><em>(no rows)</em></p>"
        head = "".join(f"<th>{html.escape(str(c))}</th>" for c in p.columns)
        cls = ["num" if _numeric(p[c]) else "" for c in p.columns]
        rows = []
        for row in p.itertuples(index=False):
            cells = "".join(
                f'<td class="{k}">{html.escape(str(v))}</td>' for k, v in zip(cls, row, strict=True)
            )
            rows.append(f"<tr>{cells}</tr>")
        return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(rows)}</tbody></table>"

    def write(self, folder: Path) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(folder / f"{self.name}.csv", self.data.to_csv(index=False))
        atomic_write_text(folder / f"{self.name}.md", f"# {self.title}\n\n{self._md_body()}")
        atomic_write_text(folder / f"{self.name}.tex", self.latex())

    def _md_body(self) -> str:
        parts = [self.caption + "\n\n" if self.caption else "", self.markdown()]
        parts += [f"\n{n}\n" for n in self.notes]
        return "".join(parts)


def _numeric(col: pd.Series) -> bool:
    vals = [v for v in col if v not in ("", "inf")]
    return bool(vals) and all(re.fullmatch(r"-?\d+(\.\d+)?( \*)?", str(v)) for v in vals)


def _latex_escape(text: str) -> str:
    return text.replace("\n", " ")


@dataclass
class Document:
    """The blocks of a report, rendered to Markdown and HTML alike."""

    title: str
    blocks: list[tuple[str, Any]] = field(default_factory=list)

    def heading(self, text: str, level: int = 2) -> None:
        self.blocks.append(("h", (level, text)))

    def text(self, md: str) -> None:
        self.blocks.append(("p", md))

    def bullets(self, items: list[str]) -> None:
        if items:
            self.blocks.append(("ul", items))

    def table(self, table: Table) -> None:
        self.blocks.append(("table", table))

    def figure(self, paths: list[Path] | None, caption: str) -> None:
        if paths:
            self.blocks.append(("figure", (paths, caption)))

    def tables(self) -> list[Table]:
        return [b for k, b in self.blocks if k == "table"]

    def markdown(self, folder: Path) -> str:
        out = [f"# {self.title}\n"]
        for kind, b in self.blocks:
            if kind == "h":
                out.append(f"\n{'#' * b[0]} {b[1]}\n")
            elif kind == "p":
                out.append(f"\n{b}\n")
            elif kind == "ul":
                out.append("\n" + "".join(f"- {i}\n" for i in b))
            elif kind == "table":
                files = f"[csv](tables/{b.name}.csv), [tex](tables/{b.name}.tex)"
                out.append(f"\n**{b.title}** ({files})\n\n")
                out.append(b._md_body())
            elif kind == "figure":
                paths, caption = b
                png = next(p for p in paths if p.suffix == ".png")
                svg = next((p for p in paths if p.suffix == ".svg"), None)
                rel = png.relative_to(folder).as_posix()
                extra = f" ([svg]({svg.relative_to(folder).as_posix()}))" if svg else ""
                out.append(f"\n![{caption}]({rel})\n\n_{caption}_{extra}\n")
        return "".join(out)

    def html(self, folder: Path) -> str:
        body = [f"<h1>{html.escape(self.title)}</h1>"]
        for kind, b in self.blocks:
            if kind == "h":
                body.append(f"<h{b[0]}>{_inline(b[1])}</h{b[0]}>")
            elif kind == "p":
                body.append(f"<p>{_inline(b)}</p>")
            elif kind == "ul":
                body.append("<ul>" + "".join(f"<li>{_inline(i)}</li>" for i in b) + "</ul>")
            elif kind == "table":
                body.append(f"<h4>{_inline(b.title)}</h4>")
                if b.caption:
                    body.append(f"<p class='cap'>{_inline(b.caption)}</p>")
                body.append(b.html())
                body += [f"<p class='note'>{_inline(n)}</p>" for n in b.notes]
            elif kind == "figure":
                paths, caption = b
                png = next(p for p in paths if p.suffix == ".png")
                data = base64.b64encode(png.read_bytes()).decode("ascii")
                body.append(
                    f"<figure><img src='data:image/png;base64,{data}' alt='{html.escape(caption)}'>"
                    f"<figcaption>{_inline(caption)}</figcaption></figure>"
                )
        return _PAGE.format(title=html.escape(self.title), body="\n".join(body))

    def write(self, folder: Path) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        for t in self.tables():
            t.write(folder / "tables")
        atomic_write_text(folder / "index.md", self.markdown(folder))
        atomic_write_text(folder / "index.html", self.html(folder))
        return folder / "index.md"


def _inline(md: str) -> str:
    """The little inline Markdown the report uses (code, bold, links) as HTML."""
    text = html.escape(md)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    text = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", text)
    text = re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r"<a href='\2'>\1</a>", text)
    return text


_PAGE = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font-family: system-ui, sans-serif; margin: 2em auto; max-width: 80em; color: #222; }}
table {{ border-collapse: collapse; font-size: 0.85em; margin: 0.5em 0 1.5em; }}
thead th {{ border-top: 2px solid #222; border-bottom: 1px solid #222; padding: 2px 8px; }}
tbody tr:last-child td {{ border-bottom: 2px solid #222; }}
td {{ padding: 2px 8px; }} td.num {{ text-align: right; font-variant-numeric: tabular-nums; }}
figure img {{ max-width: 100%; }} figcaption, .cap, .note {{ font-size: 0.85em; color: #555; }}
code {{ background: #f3f3f3; padding: 0 3px; }}
</style></head>
<body>
{body}
</body></html>
"""
