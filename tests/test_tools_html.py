"""make html (tools/build_html.py): every link and image of the static pages resolves, every image has alt
text, every page links the overview and its neighbours in reading order, and the index lists every page; the
pages load nothing from outside, their navigation bar stays on one line, table headers stand over their columns
without a row of index names, and printed output breaks lines at spaces only."""

import functools
import hashlib
import importlib.util
import re
import subprocess
from pathlib import Path
from urllib.parse import unquote, urlsplit

import nbformat
import pytest
from bs4 import BeautifulSoup

ROOT = Path(__file__).resolve().parents[1]
# Reading order: the overview (00_) first, then the notebooks in the Makefile's (sorted) order.
NOTEBOOKS = sorted((ROOT / "notebooks").glob("[0-9]*.ipynb"))

spec = importlib.util.spec_from_file_location("build_html", ROOT / "tools" / "build_html.py")
build_html = importlib.util.module_from_spec(spec)
spec.loader.exec_module(build_html)


def _digests():
    return {nb.name: hashlib.sha256(nb.read_bytes()).hexdigest() for nb in NOTEBOOKS}


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("html")
    before = _digests()
    done = subprocess.run(["make", "--no-print-directory", "-C", str(ROOT), "html", f"HTML_DIR={out}"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "Alternative text is missing" not in done.stdout + done.stderr
    assert _digests() == before, "make html changed a notebook"
    return out


@functools.lru_cache(maxsize=None)
def soup(path):
    # The embedded figures' base64 data make up most of a page: parse without it (a src stays "data:...").
    text = re.sub(r'(src="data:[^;,"]*[;,])[^"]*"', r'\1"', path.read_text(encoding="utf-8"))
    return BeautifulSoup(text, "html.parser")


def test_one_page_per_notebook_and_an_index(site):
    pages = sorted(p.name for p in site.glob("*.html"))
    assert pages == sorted([f"{nb.stem}.html" for nb in NOTEBOOKS] + ["index.html"])
    index = soup(site / "index.html")
    listed = [(a["href"], a.get_text(" ", strip=True)) for a in index.select("main li a")]
    titles = [build_html.first_heading(nbformat.read(nb, as_version=4)) for nb in NOTEBOOKS]
    assert listed == [(f"{nb.stem}.html", title) for nb, title in zip(NOTEBOOKS, titles)]
    assert all(titles)


def test_every_page_links_the_overview_and_its_neighbours(site):
    order = [f"{nb.stem}.html" for nb in NOTEBOOKS]
    assert order[0].startswith("00_")
    for i, name in enumerate(order):
        page = soup(site / name)
        navs = page.select("nav.fp-nav")
        assert len(navs) == 2, name  # top and bottom
        for nav in navs:
            hrefs = [a["href"] for a in nav.find_all("a")]
            assert order[0] in hrefs and "index.html" in hrefs
            prev = nav.find("a", rel="prev")
            nxt = nav.find("a", rel="next")
            assert (prev["href"] if prev else None) == (order[i - 1] if i > 0 else None), name
            assert (nxt["href"] if nxt else None) == (order[i + 1] if i + 1 < len(order) else None), name


def test_every_link_and_image_resolves(site):
    checked = 0
    for page in sorted(site.glob("*.html")):
        for element in soup(page).find_all(href=True) + soup(page).find_all(src=True):
            url = element.get("href") if element.has_attr("href") else element.get("src")
            parts = urlsplit(url)
            if parts.scheme in ("http", "https", "data", "mailto"):
                continue
            assert not parts.scheme, f"{page.name}: {url}"
            target = (page.parent / unquote(parts.path)).resolve() if parts.path else page
            assert target.is_file(), f"{page.name}: {url} -> {target} does not exist"
            assert site.resolve() in target.parents, f"{page.name}: {url} leaves the site's folder"
            if parts.fragment:
                assert target.suffix == ".html", f"{page.name}: {url}"
                ids = {e["id"] for e in soup(target).find_all(id=True)}
                assert parts.fragment in ids or unquote(parts.fragment) in ids, f"{page.name}: {url}: no such anchor"
            checked += 1
    assert checked > 100


def test_every_image_has_alt_text(site):
    for page in sorted(site.glob("*.html")):
        for img in soup(page).find_all("img"):
            alt = (img.get("alt") or "").strip()
            assert alt and alt != build_html.PLACEHOLDER_ALT, f"{page.name}: an image without alt text"


def test_figure_paths_in_markdown_are_links_and_the_animation_is_shown(site):
    figures = {p.name for p in (ROOT / "figures").iterdir()}
    gifs_named = {}
    for nb in NOTEBOOKS:
        page = soup(site / f"{nb.stem}.html")
        for markdown in page.select(".jp-MarkdownOutput"):
            for code in markdown.find_all("code"):
                match = re.fullmatch(r"figures/([\w.-]+\.\w+)(/\.\w+)*", code.get_text())
                if match and match.group(1) in figures:
                    assert code.find_parent("a") is not None, f"{nb.name}: {code.get_text()} is not a link"
        text = "".join(c.source for c in nbformat.read(nb, as_version=4).cells if c.cell_type == "markdown")
        for name in set(re.findall(r"figures/([\w.-]+\.gif)", text)) & figures:
            gifs_named.setdefault(name, nb)
    assert "morphing.gif" in gifs_named
    for name, nb in gifs_named.items():
        shown = [img for img in soup(site / f"{nb.stem}.html").find_all("img") if img["src"] == f"figures/{name}"]
        assert shown, f"{nb.name} names figures/{name} but its page does not show it"


@pytest.mark.parametrize("source, title", [
    ('ax.set(xlabel="x", title="Figure 5: tip angle")', "Figure 5: tip angle"),
    ('a.set_title("left panel")\nfig.suptitle(f"the whole figure, k = {k:.1f} mm/rad")\nb.set_title("right")',
     "the whole figure, k = … mm/rad"),
    ('fig.suptitle(f"first part {x} " + "and the second part")', "first part … and the second part"),
    ('a.set_title("the tip angle")\nb.set(title="its error")', "the tip angle; its error"),
    ('for ax in axes:\n    ax.set_title(f"L_b = {L_b:.0f} mm")', None),
    ("%matplotlib inline\nplt.title('a title from pyplot')", "a title from pyplot"),
    ("plt.plot(x, y)", None),
])
def test_figure_title_from_the_cell_source(source, title):
    assert build_html.figure_title(source) == title


# -- nothing from outside -------------------------------------------------------------------

def _remote(url):
    url = (url or "").strip()
    return url.startswith("//") or urlsplit(url).scheme in ("http", "https", "ftp")


_CSS_COMMENT = re.compile(r"/\*.*?\*/", re.DOTALL)
_CSS_REMOTE = re.compile(r"""@import\s+(?:url\()?\s*['"]?\s*(?:https?:)?//|url\(\s*['"]?\s*(?:https?:)?//""", re.IGNORECASE)
_LOADERS = re.compile(r"require(?:\.min)?\.js|requirejs|mathjax|mermaid", re.IGNORECASE)


def remote_loads(page):
    """What a parsed page would fetch from outside: remote script, stylesheet, frame or media sources, remote
    URLs or imports in inline scripts, remote @import/url() in styles, and any require.js, MathJax or mermaid
    loader. Links to read (``<a href>``) are not loads."""
    found = []
    for element in page.find_all(["script", "img", "iframe", "frame", "source", "video", "audio", "track",
                                  "embed", "input"], src=True):
        if _remote(element["src"]):
            found.append(f"<{element.name} src={element['src']}>")
    found += [f"<object data={e['data']}>" for e in page.find_all("object", data=True) if _remote(e["data"])]
    found += [f"<link href={e['href']}>" for e in page.find_all("link", href=True) if _remote(e["href"])]
    for script in page.find_all("script"):
        code = script.get("src", "") + " " + script.get_text()
        if re.search(r"(?:https?:)?//[\w.-]+\.\w+/|\bimport\s*\(", code):
            found.append(f"<script> fetching from outside: {code.strip()[:80]!r}")
        if match := _LOADERS.search(code):
            found.append(f"<script> loading {match.group(0)}")
    styles = [tag.get_text() for tag in page.find_all("style")] + [tag["style"] for tag in page.find_all(style=True)]
    found += [f"style: {m.group(0)}" for text in styles for m in _CSS_REMOTE.finditer(_CSS_COMMENT.sub("", text))]
    return found


def test_pages_load_nothing_from_outside(site):
    pages = sorted(site.glob("*.html"))
    assert len(pages) == len(NOTEBOOKS) + 1
    for page in pages:
        assert remote_loads(soup(page)) == [], page.name


def test_remote_loads_finds_what_nbconvert_s_lab_template_loads():
    head = BeautifulSoup("""<head>
<script src="https://cdnjs.cloudflare.com/ajax/libs/require.js/2.1.10/require.min.js"></script>
<script src="https://cdnjs.cloudflare.com/ajax/libs/mathjax/2.7.7/latest.js?config=TeX-AMS_CHTML-full,Safe"> </script>
<script type="module">const m = (await import("https://cdnjs.cloudflare.com/ajax/libs/mermaid/11.10.0/mermaid.esm.min.mjs"));</script>
<script src="static/require.js"></script>
<link rel="stylesheet" href="//fonts.example.org/css">
<style>/* https://meyerweb.com/ only a comment */ @import url("https://fonts.example.org/x.css");</style>
</head><body><a href="https://doi.org/10.3390/machines11010104">the paper</a><img src="figures/x.png"></body>""",
                         "html.parser")
    found = remote_loads(head)
    assert sum("require.js" in f or "require.min.js" in f for f in found) >= 2  # the remote one, and a local copy
    assert any("mathjax" in f.lower() for f in found) and any("mermaid" in f for f in found)
    assert any(f.startswith("<link") for f in found) and any(f.startswith("style:") for f in found)
    assert not any("doi.org" in f or "meyerweb" in f or "figures/x.png" in f for f in found)


def _markdown(cell_source):
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(cell_source)])


PRIORITY = ["application/vnd.jupyter.widget-view+json", "application/javascript", "text/html", "text/markdown",
            "image/svg+xml", "text/vnd.mermaid", "text/latex", "image/png", "image/jpeg", "text/plain"]


@pytest.mark.parametrize("source, needs", [
    ("The tip angle $\\beta$ grows with $\\Delta L$.", ["cell 0: TeX maths $\\beta$"]),
    ("$$L_m = (L_a + L_b)/2$$", ["cell 0: TeX maths $$L_m = (L_a + L_b)/2$$"]),
    ("inline \\(k\\beta\\) maths", ["cell 0: TeX maths \\("]),
    ("```mermaid\ngraph LR; A-->B\n```", ["cell 0: a mermaid diagram"]),
    ("a shell variable `$HOME` and `$PATH`, a price of 5 $ alone", []),
    ("```python\nprint(f'${x}$')\n```", []),
    ("no maths: L_a − L_b = kβ (Eq 20)", []),
])
def test_needs_scripts_finds_maths_and_diagrams_in_markdown(source, needs):
    assert build_html.needs_scripts(_markdown(source), PRIORITY) == needs


def test_needs_scripts_reads_the_output_a_page_shows():
    cell = nbformat.v4.new_code_cell("x")
    cell.outputs = [nbformat.v4.new_output("display_data", data={"text/latex": "$x$", "text/plain": "x"}),
                    nbformat.v4.new_output("display_data", data={"text/latex": "$x$", "text/html": "<b>x</b>"})]
    nb = nbformat.v4.new_notebook(cells=[cell])
    assert build_html.needs_scripts(nb, PRIORITY) == ["cell 0: a LaTeX output"]  # the first one: LaTeX before text


def test_no_notebook_needs_a_script():
    # No markdown of the notebooks has TeX maths or a diagram: the pages drop MathJax and mermaid, vendor nothing.
    for nb in NOTEBOOKS:
        assert build_html.needs_scripts(nbformat.read(nb, as_version=4), PRIORITY) == [], nb.name


def test_the_build_refuses_a_notebook_that_needs_a_script(tmp_path):
    path = tmp_path / "00_maths.ipynb"
    nbformat.write(_markdown("# A page\n\nThe angle $\\beta$."), path)
    with pytest.raises(SystemExit, match=r"00_maths.ipynb: cell 0: TeX maths \$\\beta\$, which the pages do not"):
        build_html.build([path], tmp_path / "html", tmp_path / "no-figures")


# -- the navigation bar ---------------------------------------------------------------------

# At 1,280 px the bar has about 1,195 px for its text; 100 characters of it took 636 px in Chromium.
NAV_CHARACTERS = 120


def _css(page):
    """The page's style sheets in document order, comments removed."""
    return _CSS_COMMENT.sub("", "\n".join(tag.get_text() for tag in page.find_all("style")))


def _last_rule(css, selector):
    """The declarations of the last rule whose selector list is exactly ``selector``."""
    rules = re.findall(r"(?:^|(?<=}))\s*([^{}]+?)\s*\{([^{}]*)\}", css)
    found = [body for sel, body in rules if " ".join(sel.split()) == selector]
    return dict((k.strip(), v.strip()) for k, v in (d.split(":", 1) for d in found[-1].split(";") if ":" in d)) \
        if found else {}


@pytest.mark.parametrize("title, label", [
    ("04 · Figure 6: the error of the simplified inverse kinematics, and the \"less than 2 %\" claim", "04 · Figure 6"),
    ("05b · The paper's own forward model (Eqs 1–8, Eq 4) and the mobility count (Eq 11)",
     "05b · The paper's own forward model"),
    ("06 · The simplified IK over the whole workspace, and where its error on Table 1 comes from",
     "06 · The simplified IK over the whole workspace"),
    ("07 · Real time", "07 · Real time"),
])
def test_short_title(title, label):
    assert build_html.short_title(title) == label


def test_the_navigation_bar_stays_on_one_line(site):
    pages = [soup(site / f"{nb.stem}.html") for nb in NOTEBOOKS]
    for nb, page in zip(NOTEBOOKS, pages):
        for nav in page.select("nav.fp-nav"):
            text = " ".join(nav.get_text(" ").split())
            assert len(text) <= NAV_CHARACTERS, f"{nb.name}: {text}"
        css = _css(page)
        assert _last_rule(css, ".fp-nav").get("white-space") == "nowrap", nb.name
        assert _last_rule(css, ".fp-nav").get("display") == "flex", nb.name
        shrink = _last_rule(css, ".fp-nav > a[rel]")
        assert shrink.get("text-overflow") == "ellipsis" and shrink.get("overflow") == "hidden", nb.name
    # the labels: each page's short title; its whole title in the link's title (a tooltip)
    titles = {f"{nb.stem}.html": build_html.first_heading(nbformat.read(nb, as_version=4)) for nb in NOTEBOOKS}
    for nb, page in zip(NOTEBOOKS, pages):
        for link in page.select("nav.fp-nav a[rel]"):
            assert link.get("title") == titles[link["href"]], nb.name
            assert link.get_text(" ", strip=True).strip("←→ ") == build_html.short_title(titles[link["href"]])


# -- tables ---------------------------------------------------------------------------------

def _output_tables(page):
    return [t for t in page.select(".jp-OutputArea-output table") if t.find("thead") and t.find("tbody")]


def _is_index_name_row(cells):
    texts = [c.get_text(strip=True) for c in cells]
    n = next((i for i, t in enumerate(texts) if not t), len(texts))
    return 0 < n < len(texts) and not any(texts[n:])


def test_no_table_has_a_row_of_index_names(site):
    tables, named = 0, 0
    for nb in NOTEBOOKS:
        for table in _output_tables(soup(site / f"{nb.stem}.html")):
            tables += 1
            rows = table.find("thead").find_all("tr", recursive=False)
            assert not any(_is_index_name_row(r.find_all(["th", "td"], recursive=False)) for r in rows[1:]), \
                f"{nb.name}: {[c.get_text(strip=True) for c in rows[-1].find_all(['th', 'td'])]}"
            named += bool(rows[-1].find(["th", "td"]).get_text(strip=True))
    assert tables > 30 and named > 20  # the index names stand in the header row instead


def _stated(cell):
    match = re.search(r"text-align\s*:\s*([\w-]+)", (cell.get("style") or "") if cell is not None else "")
    return match.group(1) if match else None


def test_table_headers_are_aligned_as_their_columns(site):
    checked = 0
    for nb in NOTEBOOKS:
        page = soup(site / f"{nb.stem}.html")
        for table in _output_tables(page):
            body = build_html.table_grid(table.find("tbody").find_all("tr", recursive=False))
            for line in build_html.table_grid(table.find("thead").find_all("tr", recursive=False)):
                for col, cell in enumerate(line):
                    if cell is None or int(cell.get("colspan", 1)) > 1:
                        continue
                    column = {_stated(row[col]) if col < len(row) else None for row in body}
                    if len(column) == 1 and None not in column:  # the cells state it; the header must too
                        assert _stated(cell) == column.pop(), f"{nb.name}: {cell.get_text(strip=True)}"
                        checked += 1
                    else:  # the stylesheet aligns both (right, in an output)
                        assert _stated(cell) in (None, "right"), f"{nb.name}: {cell.get_text(strip=True)}"
        # markdown tables: browsers centre a header cell over left-aligned cells
        assert _last_rule(_css(page), ".jp-RenderedMarkdown.jp-RenderedHTMLCommon th").get("text-align") == "left"
    assert checked > 10


def test_layout_tables_on_a_dataframe():
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame({"parameters": ["a b", "c"], "value": [1.215e-19, 2.5]},
                         index=pd.MultiIndex.from_tuples([("x", 1), ("x", 2)], names=["objective", "stage"]))
    frame = frame.set_index("parameters", append=True)
    page = BeautifulSoup(build_html.layout_tables(frame.to_html()), "html.parser")
    rows = page.find("thead").find_all("tr")
    assert [[c.get_text(strip=True) for c in r.find_all("th")] for r in rows] == [
        ["objective", "stage", "parameters", "value"]]
    assert "fp-nowrap" in page.find("td").get("class", [])  # 1.215000e-19 on one line
    styled = BeautifulSoup(build_html.layout_tables(
        '<table><thead><tr><th></th><th>claim</th></tr><tr><th>id</th><th></th></tr></thead><tbody>'
        '<tr><th>ratio</th><td style="text-align: left; vertical-align: top">a leave-one-out claim</td></tr>'
        '</tbody></table>'), "html.parser")
    assert [th.get_text() for th in styled.find("thead").find_all("th")] == ["id", "claim"]
    assert styled.find("thead").find_all("th")[1]["style"] == "text-align: left"
    assert str(styled.find("td").span) == '<span class="fp-nowrap">leave-one-out</span>'


def test_layout_tables_keeps_the_columns_name_as_a_title():
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame([[1, 2]], columns=pd.Index(["X_m", "Z_m"], name="column"),
                         index=pd.MultiIndex.from_tuples([(2, "0.05")], names=["table", "delta_L"]))
    head = BeautifulSoup(build_html.layout_tables(frame.to_html()), "html.parser").find("thead")
    assert [[c.get_text(strip=True) for c in r.find_all("th")] for r in head.find_all("tr")] == [
        ["table", "delta_L", "X_m", "Z_m"]]
    assert head.find_all("th")[1]["title"] == "columns: column"


def test_layout_tables_leaves_several_column_levels_above_the_index_names():
    pd = pytest.importorskip("pandas")
    frame = pd.DataFrame([[1, 2]], columns=pd.MultiIndex.from_tuples([("a", "b"), ("a", "c")]))
    frame.index.name = "row"
    rows = BeautifulSoup(build_html.layout_tables(frame.to_html()), "html.parser").find("thead").find_all("tr")
    assert [[c.get_text(strip=True) for c in r.find_all("th")] for r in rows] == [["", "a"], ["row", "b", "c"]]


# -- printed output -------------------------------------------------------------------------

# Where a browser may break a line inside a run of characters ("1.5e-|19", "2026-12-|15", "0.06–|0.17", "a/|b").
_BREAKABLE_RUN = re.compile(r"\S[-\u2013\u2014/]\S")


def _unprotected_runs(element):
    return [s for s in element.find_all(string=True)
            if s.find_parent(class_="fp-nowrap") is None and _BREAKABLE_RUN.search(s)]


def test_printed_output_breaks_lines_at_spaces_only(site):
    kept = 0
    for nb in NOTEBOOKS:
        page = soup(site / f"{nb.stem}.html")
        rule = _last_rule(_css(page), ".jp-OutputArea-output pre")  # the last one wins over lab's break-all
        assert rule.get("word-break") == "normal" and rule.get("overflow-wrap") == "normal", nb.name
        assert rule.get("white-space") == "pre-wrap" and rule.get("overflow-x") == "auto", nb.name
        assert _last_rule(_css(page), ".fp-nowrap, .jp-RenderedHTMLCommon .fp-nowrap").get("white-space") == "nowrap"
        for element in page.select(".jp-OutputArea-output pre, .jp-OutputArea-output td, .jp-OutputArea-output th"):
            assert _unprotected_runs(element) == [], f"{nb.name}: {_unprotected_runs(element)[:3]}"
            kept += len(element.select(".fp-nowrap")) + ("fp-nowrap" in element.get("class", []))
    assert kept > 100


def test_keep_words_whole():
    assert build_html.keep_words_whole("recorded 2026-12-15 at 10:03; 0.06–0.17 points, L_d*(moment)") == (
        'recorded <span class="fp-nowrap">2026-12-15</span> at 10:03; <span class="fp-nowrap">0.06–0.17</span> '
        'points, <span class="fp-nowrap">L_d*(moment)</span>')
    assert build_html.keep_words_whole('<span class="ansi-red-fg">a-b</span> F -&gt; 0, |λ₂| (mm) ok') == (
        '<span class="ansi-red-fg"><span class="fp-nowrap">a-b</span></span> F <span class="fp-nowrap">-&gt;</span> 0, '
        '<span class="fp-nowrap">|λ₂|</span> (mm) ok')
