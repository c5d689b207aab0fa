"""Static HTML pages of the executed notebooks, read without running anything (``make html``).

    python tools/build_html.py [--output-dir html] OVERVIEW.ipynb NB.ipynb [...]

The notebooks are given in reading order (the overview first). Nothing is executed: the
pages show the stored outputs, PNG figures embedded. What the pages add to nbconvert's
``lab`` template (the template ``tools/html_template/flexpanel``):

- a navigation bar at the top and the bottom of every page, on one line: the page index,
  the overview, and the previous and next page in reading order (by their short titles,
  :func:`short_title`, the whole title as the link's tooltip);
- ``html/index.html``, every page with its title (the notebook's first markdown heading);
- alt text on every figure: :class:`FigureAltText` takes it from the code cell that drew the
  figure (the figure's title, else the nearest preceding markdown heading) and stores it
  where nbconvert's templates look for it, the output's ``metadata["image/png"]["alt"]``;
- links: ``.ipynb`` links between the notebooks point at their pages, and plain-text paths
  to files of ``figures/`` in markdown (``figures/xyz.png``, ``figures/xyz.png/.pdf``)
  become links; ``figures/`` is copied into the output folder, so the pages work from
  there and the folder can be moved as a whole;
- animations: after the first markdown cell that names a GIF of ``figures/`` (the notebook
  saves it but does not display it), the page shows it;
- nothing from outside: the pages load no script (no require.js, MathJax or mermaid; no
  notebook needs them) and no stylesheet, so they read offline;
- tables (:class:`TableLayout`, in the pages only, the stored outputs are left as they are):
  a DataFrame's index names stand in its column header row instead of a row of their own,
  a header takes the alignment its column's cells are given, and a cell of numbers stays on
  one line;
- lines break at spaces only: printed output wraps there and scrolls where a word is wider
  than the page, and no number, date, range or path in it or in a table is broken at its
  hyphen, dash or slash (:func:`keep_words_whole`).

The build fails if nbconvert warns that alternative text is missing, if a page has an
image without alt text, or if a notebook needs one of the scripts the pages leave out
(TeX maths or a mermaid diagram in markdown, a LaTeX or mermaid output, widgets).
"""

from __future__ import annotations

import argparse
import ast
import copy
import html
import logging
import re
import shutil
import sys
from pathlib import Path

import nbformat
from bs4 import BeautifulSoup
from nbconvert import HTMLExporter
from nbconvert.filters import ansi2html
from nbconvert.preprocessors import Preprocessor

TEMPLATE_DIR = Path(__file__).resolve().parent / "html_template"
TEMPLATE_NAME = "flexpanel"
FIGURES = "figures"
IMAGE_TYPES = ("image/png", "image/jpeg")
# What HTMLExporter writes into an <img> without alt text (and then warns).
PLACEHOLDER_ALT = "No description has been provided for this image"

_HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")


def plain(markdown: str) -> str:
    """Markdown inline text as plain text (emphasis, code spans and links unwrapped)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", markdown)
    text = re.sub(r"(\*\*|__|\*|_|`)", "", text)
    return " ".join(text.split())


def headings(source: str):
    """The markdown headings of a cell's source, in order, as plain text (fenced code skipped)."""
    fenced = False
    for line in source.splitlines():
        if line.lstrip().startswith(("```", "~~~")):
            fenced = not fenced
            continue
        match = None if fenced else _HEADING.match(line)
        if match:
            yield plain(match.group(2))


def first_heading(nb) -> str | None:
    """The notebook's first markdown heading, the page's title."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for heading in headings(cell.source):
                return heading
    return None


def short_title(title: str) -> str:
    """The navigation bar's label of a page: its title up to the first ": ", " (" or ", ".

    >>> short_title("04 · Figure 6: the error of the simplified inverse kinematics, and the claim")
    '04 · Figure 6'
    >>> short_title("06 · The simplified IK over the whole workspace, and where its error comes from")
    '06 · The simplified IK over the whole workspace'
    >>> short_title("01 · Table 1")
    '01 · Table 1'
    """
    cut = min((i for i in (title.find(sep) for sep in (": ", " (", ", ")) if i > 0), default=len(title))
    return title[:cut]


# What only a script the pages leave out would render (nbconvert's lab template loads MathJax for
# TeX maths and mermaid for diagrams): maths in markdown, outside code, as nbconvert's markdown
# renderer delimits it; a mermaid code block; an output shown as one of these kinds.
_CODE = re.compile(r"^\s*(```|~~~).*?^\s*\1[^\n]*$|`[^`\n]+`", re.MULTILINE | re.DOTALL)
_MATHS = re.compile(r"\$\$.+?\$\$|(?<![$\\])\$[^$\n]+?(?<![$\\])\$|\\\(|\\\[|\\begin\{", re.DOTALL)
_MERMAID = re.compile(r"^\s*(```|~~~)\s*mermaid", re.MULTILINE)
_SCRIPTED_OUTPUTS = {"text/latex": "a LaTeX output", "text/vnd.mermaid": "a mermaid output",
                     "application/vnd.jupyter.widget-view+json": "a widget", "application/javascript": "JavaScript"}


def _markdown_needs(source: str) -> list[str]:
    found = ["a mermaid diagram"] if _MERMAID.search(source) else []
    if match := _MATHS.search(_CODE.sub("", source)):
        found.append(f"TeX maths {match.group(0)[:40]}")
    return found


def needs_scripts(nb, priority) -> list[str]:
    """What in a notebook a static page could show only with a script from outside, one line
    each (none: the page needs no script). ``priority``: the exporter's display_data_priority,
    which picks the kind of each output that the page shows."""
    found = ["widget state in the notebook's metadata"] if "widgets" in nb.metadata else []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "markdown":
            found += [f"cell {i}: {what}" for what in _markdown_needs(cell.source)]
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            shown = next((kind for kind in priority if kind in data), None)
            if shown in _SCRIPTED_OUTPUTS:
                found.append(f"cell {i}: {_SCRIPTED_OUTPUTS[shown]}")
            elif shown == "text/markdown":
                found += [f"cell {i}, an output: {what}" for what in _markdown_needs(data[shown])]
    return found


# -- alt text -------------------------------------------------------------------------------

def _literal_text(node) -> str | None:
    """The text of a string expression: literals, f-strings and ``+`` of them; whatever is
    computed (an f-string's replacement field, a call, a name) reads "…"."""
    if isinstance(node, ast.Constant) and isinstance(node.value, str):
        return node.value
    if isinstance(node, ast.JoinedStr):
        return "".join(str(v.value) if isinstance(v, ast.Constant) else "…" for v in node.values)
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Add):
        left, right = _literal_text(node.left), _literal_text(node.right)
        if left is None and right is None:
            return None
        return (left if left is not None else "…") + (right if right is not None else "…")
    return None


def _informative(text: str) -> bool:
    """At least three words of literal text: not a title made mostly of computed values."""
    return len(re.findall(r"[^\W\d_]{2,}", text)) >= 3


def figure_title(source: str) -> str | None:
    """The title that a code cell gives its figure, read from its source without running it.

    The string argument of ``suptitle(...)`` (the figure's title; the last one), else the
    distinct string arguments of ``set_title(...)``, ``title(...)`` and ``title=...`` (the
    panels' titles) in source order, joined by "; ". Arguments that are not string
    expressions are passed over; computed parts read "…", and a title with computed parts
    counts only with at least three words of literal text. None when no title counts.

    >>> figure_title('ax.set(xlabel="x", title="Figure 5: tip angle vs. length")')
    'Figure 5: tip angle vs. length'
    >>> figure_title('a.set_title("left panel title")\\nfig.suptitle(f"Whole figure, k = {k:.1f} mm/rad")')
    'Whole figure, k = … mm/rad'
    >>> figure_title('a.set(title="angles of the tip")\\nb.set_title("their difference, in degrees")')
    'angles of the tip; their difference, in degrees'
    >>> print(figure_title("plt.plot(x, y)"), figure_title('ax.set_title(f"L_b = {L_b} mm")'))
    None None
    """
    try:
        tree = ast.parse(source)
    except SyntaxError:  # IPython magics or shell escapes: read the Python lines only
        lines = [line for line in source.splitlines() if not line.lstrip().startswith(("%", "!"))]
        try:
            tree = ast.parse("\n".join(lines))
        except SyntaxError:
            return None
    figure, panels = [], []  # (position, text)
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        name = getattr(node.func, "attr", getattr(node.func, "id", None))
        candidates = []
        if name in ("suptitle", "set_title", "title") and node.args:
            candidates.append((figure if name == "suptitle" else panels, node.args[0]))
        candidates += [(panels, k.value) for k in node.keywords if k.arg == "title"]
        for found, argument in candidates:
            text = _literal_text(argument)
            if text is not None and text.strip() and ("…" not in text or _informative(text)):
                found.append(((argument.lineno, argument.col_offset), " ".join(text.split())))
    if figure:
        return max(figure)[1]
    titles = list(dict.fromkeys(text for _, text in sorted(panels)))
    return "; ".join(titles) if titles else None


class FigureAltText(Preprocessor):
    """Give every image output without alt text one: the figure's title, else the nearest
    preceding markdown heading, else the notebook's title.

    The alt text goes into ``output.metadata[mimetype]["alt"]``, which nbconvert's
    ``classic`` template reads (then ``output.metadata["alt"]``, then ``cell.metadata["alt"]``);
    its ``lab`` template, the default of ``--to html``, reads none of them, and
    HTMLExporter then fills in "No description has been provided for this image" and warns
    "Alternative text is missing": the template ``flexpanel`` adds the attribute from there.
    """

    def preprocess(self, nb, resources):
        heading = first_heading(nb) or resources.get("metadata", {}).get("name", "figure")
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                heading = next(reversed(list(headings(cell.source))), heading)
                continue
            if cell.cell_type != "code":
                continue
            title = None
            for output in cell.get("outputs", []):
                for mimetype in IMAGE_TYPES:
                    if mimetype not in output.get("data", {}):
                        continue
                    metadata = output.setdefault("metadata", {})
                    if metadata.get(mimetype, {}).get("alt") or metadata.get("alt") or cell.metadata.get("alt"):
                        continue
                    if title is None:
                        title = figure_title(cell.source) or heading
                    metadata.setdefault(mimetype, {})["alt"] = title
        return nb, resources


# -- links ----------------------------------------------------------------------------------

class PageLinks(Preprocessor):
    """Rewrite markdown links for the static pages (see the module's docstring).

    ``pages``: the notebook file names that have a page; ``figures``: the names of the files
    in ``figures/``. Records in ``resources["animations"]`` the GIFs it shows.
    """

    def __init__(self, pages, figures, **kw):
        super().__init__(**kw)
        self.pages = set(pages)
        self.figures = set(figures)

    # `figures/name.ext` or figures/name.ext, optionally followed by /.ext2 (the same figure in another format)
    _FIGURE_PATH = re.compile(
        r"(?<![\w/(\[\"'=.-])(`?)" + FIGURES + r"/([\w.-]+\.\w+)((?:/\.\w+)*)\1(?![\w/])"
    )
    _NOTEBOOK_LINK = re.compile(r"(\]\()([^)#\s]+)\.ipynb(#[^)\s]*)?(\))")

    def _figure_link(self, match):
        tick, name, others = match.group(1), match.group(2), match.group(3)
        if name not in self.figures:
            return match.group(0)
        stem = name.rsplit(".", 1)[0]
        links = [f"[{tick}{FIGURES}/{name}{tick}]({FIGURES}/{name})"]
        for extension in filter(None, others.split("/")):
            if f"{stem}{extension}" in self.figures:
                links.append(f"[{tick}{extension}{tick}]({FIGURES}/{stem}{extension})")
            else:
                links.append(f"{tick}{extension}{tick}")
        return "/".join(links)

    def _notebook_link(self, match):
        if f"{match.group(2)}.ipynb".rsplit("/", 1)[-1] not in self.pages or "/" in match.group(2):
            return match.group(0)
        return f"{match.group(1)}{match.group(2)}.html{match.group(3) or ''}{match.group(4)}"

    def rewrite(self, source: str) -> str:
        out, fenced = [], False
        for line in source.splitlines(keepends=True):
            if line.lstrip().startswith(("```", "~~~")):
                fenced = not fenced
            elif not fenced:
                line = self._NOTEBOOK_LINK.sub(self._notebook_link, line)
                line = self._FIGURE_PATH.sub(self._figure_link, line)
            out.append(line)
        return "".join(out)

    def preprocess(self, nb, resources):
        shown = resources.setdefault("animations", [])
        cells = []
        for cell in nb.cells:
            cells.append(cell)
            if cell.cell_type != "markdown":
                continue
            original = cell.source
            cell.source = self.rewrite(original)
            for name in re.findall(FIGURES + r"/([\w.-]+\.gif)", original):
                if name in self.figures and name not in shown:
                    shown.append(name)
                    alt = animation_alt(original, name).replace("[", "(").replace("]", ")")
                    cells.append(nbformat.v4.new_markdown_cell(
                        f"![{alt}]({FIGURES}/{name})\n\n*The animation [`{FIGURES}/{name}`]({FIGURES}/{name}), "
                        "shown here in the static page (the notebook saves it without displaying it).*"
                    ))
        nb.cells = cells
        return nb, resources


def animation_alt(source: str, name: str) -> str:
    """Alt text for a GIF named in a markdown cell: the opening clause of the paragraph naming it."""
    for paragraph in re.split(r"\n\s*\n", source):
        if f"{FIGURES}/{name}" in paragraph and not _HEADING.match(paragraph.strip()):
            clause = re.split(r"[;:.](?:\s|$)", plain(paragraph), maxsplit=1)[0].strip()
            if FIGURES + "/" not in clause and len(clause) > 10:
                return f"Animation: {clause}"
    return f"Animation {FIGURES}/{name}"


# -- words kept whole ------------------------------------------------------------------------

# Browsers also break a line inside a run of characters: after a hyphen, a dash, a slash, a
# bar or another sign, before an opening bracket ("1.5e-|19", "2026-12-|15", "0.06–|0.17",
# "figures/|x.csv", "-|>", "||λ|", "L_d*|(moment"). A run (between spaces) with such a place in
# it is put in a span of the class fp-nowrap (one line): the pages break lines at spaces only.
_INNER_BREAK = re.compile(r"[-\u2010-\u2015/\\|*)\]}+=<>^~?!%&#@](?=\S)|(?<=\S)[(\[{]")
_RUN = re.compile(r"\S+")
_TAG = re.compile(r"(<[^>]*>)")


def _whole_runs(text: str) -> list[tuple[str, bool]]:
    """``text`` cut into parts, each with whether it is a run to keep on one line."""
    parts, end = [], 0
    for match in _RUN.finditer(text):
        if _INNER_BREAK.search(match.group(0)):
            parts += [(text[end:match.start()], False), (match.group(0), True)]
            end = match.end()
    return [part for part in parts + [(text[end:], False)] if part[0]]


def keep_words_whole(markup: str) -> str:
    """HTML with each run of its text that a browser could break inside wrapped in
    ``<span class="fp-nowrap">`` (tags are left as they are).

    >>> keep_words_whole('max 1.5e-19 mm, <span class="x">leave-one-out</span> ok')
    'max <span class="fp-nowrap">1.5e-19</span> mm, <span class="x"><span class="fp-nowrap">leave-one-out</span></span> ok'
    """
    out = []
    for piece in _TAG.split(markup):
        if piece.startswith("<"):
            out.append(piece)
        else:
            out += [f'<span class="fp-nowrap">{t}</span>' if whole else t for t, whole in _whole_runs(piece)]
    return "".join(out)


def ansi2html_words_whole(text: str) -> str:
    """nbconvert's ``ansi2html`` filter, with :func:`keep_words_whole`: the lab template fills
    every ``<pre>`` of printed output through it (streams, plain-text results, tracebacks)."""
    return keep_words_whole(ansi2html(text))


# -- tables ---------------------------------------------------------------------------------

# A cell of numbers only ("13.23, 212.4", "1.5e-19", "07, 09") stays on one line.
_NUMBER = r"[-+\u2212]?(?:\d+(?:[.,]\d+)*(?:[eE][-+]?\d+)?|nan|NaN|inf)%?"
_NUMBERS = re.compile(rf"\(?{_NUMBER}\)?(?:(?:\s*[,;/±]\s*|\s*\+-\s*|\s+)\(?{_NUMBER}\)?)*")


def _text(cell) -> str:
    return cell.get_text(" ", strip=True)


def _span(cell, name) -> int:
    try:
        return max(1, int(cell.get(name, 1)))
    except ValueError:
        return 1


def table_grid(rows) -> list[list]:
    """The cells of a row group (``<tr>`` elements) by row and column, a cell that spans
    several rows or columns standing in each of them."""
    grid, below = [], {}  # below: column -> [cell, rows it still covers]
    for tr in rows:
        line, cells = [], list(tr.find_all(["th", "td"], recursive=False))
        while cells or any(col >= len(line) for col in below):
            col = len(line)
            if col in below:
                cell = below[col][0]
                below[col][1] -= 1
                if not below[col][1]:
                    del below[col]
                line.append(cell)
            elif cells:
                cell = cells.pop(0)
                for _ in range(_span(cell, "colspan")):
                    if _span(cell, "rowspan") > 1:
                        below[len(line)] = [cell, _span(cell, "rowspan") - 1]
                    line.append(cell)
            else:
                line.append(None)  # a hole below the row's last cell
        grid.append(line)
    return grid


def _alignment(cell) -> str | None:
    """The text-align of a cell's own style attribute, if it has one."""
    match = re.search(r"text-align\s*:\s*([\w-]+)", cell.get("style", "")) if cell is not None else None
    return match.group(1) if match else None


def _merge_index_names(thead) -> bool:
    """Move a DataFrame's index names from their own header row (names, then empty cells) into
    the leading cells of the header row above it, and remove that row; False when there is no
    such row. Where pandas wrote the columns' own name in one of those cells (the last one, with
    ``columns.name`` set), it stays as that cell's title (a tooltip)."""
    rows = thead.find_all("tr", recursive=False)
    if len(rows) < 2:
        return False
    names = rows[-1].find_all(["th", "td"], recursive=False)
    n = next((i for i, cell in enumerate(names) if not _text(cell)), len(names))
    if not 0 < n < len(names) or any(_text(cell) for cell in names[n:]):
        return False
    if any(_span(cell, "colspan") > 1 or _span(cell, "rowspan") > 1 for cell in names):
        return False
    above = table_grid(rows)[-2][:n]
    if len(above) < n or any(cell is None or cell.parent is not rows[-2]
                             or _span(cell, "colspan") > 1 or _span(cell, "rowspan") > 1 for cell in above):
        return False
    for target, name in zip(above, names[:n]):
        if _text(target):
            target["title"] = f"columns: {_text(target)}"
        target.clear()
        for child in list(name.contents):
            target.append(child.extract())
    rows[-1].decompose()
    return True


def _align_headers(table) -> bool:
    """Give each header cell of a single column the alignment that every cell of its column
    below states in its style (pandas and this project's HTML tables left-align text columns
    that way, while the page's stylesheet right-aligns header cells)."""
    thead, tbody = table.find("thead"), table.find("tbody")
    if thead is None or tbody is None:
        return False
    body = table_grid(tbody.find_all("tr", recursive=False))
    changed = False
    for line in table_grid(thead.find_all("tr", recursive=False)):
        for col, cell in enumerate(line):
            if cell is None or _span(cell, "colspan") > 1:
                continue
            stated = {_alignment(row[col]) if col < len(row) else None for row in body}
            if len(stated) == 1 and None not in stated and _alignment(cell) != (align := stated.pop()):
                style = cell.get("style", "").strip().rstrip(";")
                cell["style"] = f"{style}; text-align: {align}" if style else f"text-align: {align}"
                changed = True
    return changed


def _keep_numbers_whole(soup, table) -> bool:
    """Cells of numbers only get the class fp-nowrap; in the others, runs that a browser could
    break inside are kept whole (:func:`keep_words_whole`)."""
    changed = False
    for cell in table.find_all(["th", "td"]):
        if _NUMBERS.fullmatch(_text(cell)):
            if "fp-nowrap" not in cell.get("class", []):
                cell["class"] = [*cell.get("class", []), "fp-nowrap"]
                changed = True
            continue
        for string in cell.find_all(string=True):
            parts = _whole_runs(str(string))
            if not any(whole for _, whole in parts) or string.find_parent(class_="fp-nowrap") is not None:
                continue
            for text, whole in parts:
                string.insert_before(soup.new_tag("span", attrs={"class": "fp-nowrap"}, string=text) if whole else text)
            string.extract()
            changed = True
    return changed


def layout_tables(markup: str) -> str:
    """The HTML of an output with its tables laid out for the pages (see :class:`TableLayout`);
    the markup unchanged when it has no table."""
    if "<table" not in markup:
        return markup
    soup = BeautifulSoup(markup, "html.parser")
    changed = False
    for table in soup.find_all("table"):
        thead = table.find("thead")
        changed |= thead is not None and _merge_index_names(thead)
        changed |= _align_headers(table)
        changed |= _keep_numbers_whole(soup, table)
    return str(soup) if changed else markup


class TableLayout(Preprocessor):
    """Lay out the HTML tables of the outputs (DataFrames) for the static pages:

    - the index names (pandas writes them in a header row of their own, below the column
      names, with empty cells under every column) move into the column header row, over the
      index column they name;
    - a header cell takes the alignment that all cells of its column state (the page's
      stylesheet right-aligns header cells, over text cells a table left-aligns);
    - a cell of numbers only stays on one line, and in the others no number, date, range or
      path is broken at its hyphen, dash or slash (the class ``fp-nowrap``).

    Only the page changes: the notebook's stored output is a copy's.
    """

    def preprocess_cell(self, cell, resources, index):
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            if "text/html" in data:
                data["text/html"] = layout_tables(data["text/html"])
        return cell, resources


# -- pages ----------------------------------------------------------------------------------

class _Warnings(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def navigation(order, titles, index):
    """The links of page ``index`` in ``order`` (the overview first)."""
    def link(i):
        return {"href": f"{order[i].stem}.html", "title": titles[i], "label": short_title(titles[i])}
    return {
        "overview": link(0),
        "previous": link(index - 1) if index > 0 else None,
        "next": link(index + 1) if index + 1 < len(order) else None,
        "index": {"href": "index.html", "title": "All pages", "label": "All pages"},
    }


def index_page(order, titles) -> str:
    items = "\n".join(
        f'  <li><a href="{p.stem}.html">{html.escape(t)}</a> <span class="file">{html.escape(p.name)}</span></li>'
        for p, t in zip(order, titles)
    )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1.0">
<title>flexpanel-repro: the notebooks</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 52rem; margin: 2rem auto; padding: 0 1rem; line-height: 1.5; }}
li {{ margin: 0.4rem 0; }}
.file {{ color: #666; font-family: monospace; font-size: 0.85em; margin-left: 0.5em; }}
</style>
</head>
<body>
<main>
<h1>flexpanel-repro: the notebooks</h1>
<p>Static pages of the executed notebooks of this reproduction (their stored outputs; nothing is run).
Start with the overview. The pages link the regenerated tables and figures, copied into <code>{FIGURES}/</code>
beside them.</p>
<ol>
{items}
</ol>
</main>
</body>
</html>
"""


def build(notebooks, output_dir: Path, figures_dir: Path) -> list[Path]:
    """Write one page per notebook, the index and a copy of figures/; return the pages."""
    notebooks = [Path(n) for n in notebooks]
    output_dir.mkdir(parents=True, exist_ok=True)
    for old in output_dir.glob("*.html"):
        old.unlink()
    target_figures = output_dir / FIGURES
    if target_figures.exists():
        shutil.rmtree(target_figures)
    figures = sorted(p.name for p in figures_dir.iterdir() if p.is_file()) if figures_dir.is_dir() else []
    if figures:
        shutil.copytree(figures_dir, target_figures)

    books = [nbformat.read(p, as_version=4) for p in notebooks]
    titles = [first_heading(nb) or p.stem for nb, p in zip(books, notebooks)]

    exporter = HTMLExporter(template_name=TEMPLATE_NAME, extra_template_basedirs=[str(TEMPLATE_DIR)])
    exporter.register_filter("ansi2html", ansi2html_words_whole)
    exporter.register_preprocessor(FigureAltText(), enabled=True)
    exporter.register_preprocessor(PageLinks(pages=[p.name for p in notebooks], figures=figures), enabled=True)
    exporter.register_preprocessor(TableLayout(), enabled=True)
    warnings = _Warnings()
    exporter.log.addHandler(warnings)

    priority = exporter.config.NbConvertBase.display_data_priority
    pages, problems = [], []
    for i, (path, nb) in enumerate(zip(notebooks, books)):
        problems += [f"{path}: {what}, which the pages do not render (they load no script)"
                     for what in needs_scripts(nb, priority)]
        nb = copy.deepcopy(nb)
        nb.metadata["title"] = titles[i]
        resources = {
            "metadata": {"name": path.stem, "path": str(path.parent)},
            "flexpanel_nav": navigation(notebooks, titles, i),
        }
        warnings.messages.clear()
        body, _ = exporter.from_notebook_node(nb, resources=resources)
        problems += [f"{path}: nbconvert: {m}" for m in warnings.messages]
        missing = len(re.findall(r"<img(?![^>]*\balt=\"[^\"]+\")[^>]*>", body)) + body.count(PLACEHOLDER_ALT)
        if missing:
            problems.append(f"{path}: {missing} image(s) without alt text")
        page = output_dir / f"{path.stem}.html"
        page.write_text(body, encoding="utf-8")
        pages.append(page)
    (output_dir / "index.html").write_text(index_page(notebooks, titles), encoding="utf-8")
    if problems:
        raise SystemExit("build_html.py:\n  " + "\n  ".join(problems))
    return pages


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="+", help="the notebooks in reading order, the overview first")
    parser.add_argument("--output-dir", type=Path, default=Path("html"))
    parser.add_argument("--figures", type=Path, default=Path(FIGURES), help="folder to copy (default figures/)")
    args = parser.parse_args(argv)
    pages = build(args.notebooks, args.output_dir, args.figures)
    print(f"wrote {len(pages)} pages, {args.output_dir}/index.html and {args.output_dir}/{FIGURES}/ "
          f"(start with {pages[0]})")


if __name__ == "__main__":
    sys.exit(main())
