#!/usr/bin/env python3
"""Browser check of the rendered book: what a reader sees, in headless Chromium.

Serves the rendered HTML on 127.0.0.1 (a free port, stopped at the end) with python3's http.server,
and loads every chapter of SUMMARY.md (and print.html) in headless Chromium, once per window width
(--widths, default 1280,800). Each chapter is opened inside an iframe of that width in a small
harness page that this server adds at /__book_check__.html; the harness waits for the chapter, its
images and its fonts, measures it and writes a JSON verdict into its own DOM, which
`chromium --dump-dom` prints. No package beyond python3 and chromium is needed.

Per chapter and width it asserts:
- every <img> loaded (decoded, naturalWidth > 0);
- math: where the chapter's Markdown has `$…$` or `$$…$$`, KaTeX elements (`.katex`) are present,
  at least as many as the source has expressions, no `.katex-error`, no raw `$$` left in the text,
  the KaTeX stylesheet applies (font-family KaTeX_Main) and no KaTeX font failed to load;
- nothing overflows without a scroll bar: every table, display or inline formula, image, figure,
  listing, paragraph and list item ends inside the content column (`main`), or inside a box
  within it that scrolls (`overflow-x: auto | scroll`); and the page itself is not wider than
  the window;
- nothing is wider than its column, scrolling included: no table (its `.table-wrapper`), display
  equation (`.katex-display`) or figure has content wider than its box (it would need its
  horizontal scroll bar);
- every link to a CSV file answers with a non-empty file;
- the page fetched nothing from another origin (the book must read offline).
On the first page it also asserts that the counts it shows (`<span class="count">`) are those
that `data/headline.csv` implies (--headline), and that they are within the first screen.

Usage: book-browser-check.py --src book/src --html book/book [--headline data/headline.csv]
                     [--widths 1280,800] [--chromium PATH]
Prints one PASS/FAIL line per chapter and width, and exits 1 if any fails.
"""

import argparse
import csv
import functools
import html
import http.server
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time

HARNESS_PATH = "/__book_check__.html"

HARNESS = r"""<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>book-check</title></head>
<body>
<pre id="book-check-result">pending</pre>
<script>
(async () => {
  const out = document.getElementById('book-check-result');
  const params = new URLSearchParams(location.search);
  const page = params.get('page');
  const width = parseInt(params.get('width') || '1280', 10);
  const height = parseInt(params.get('height') || '900', 10);
  const frame = document.createElement('iframe');
  frame.style.width = width + 'px';
  frame.style.height = height + 'px';
  frame.style.border = '0';
  const loaded = new Promise(resolve => frame.addEventListener('load', resolve, {once: true}));
  frame.src = '/' + page;
  document.body.appendChild(frame);
  const withTimeout = (p, ms) => Promise.race([p, new Promise(r => setTimeout(() => r('timeout'), ms))]);
  try {
    if (await withTimeout(loaded, 15000) === 'timeout') throw new Error('page did not load in 15 s');
    const doc = frame.contentDocument;
    const win = frame.contentWindow;
    if (!doc || !doc.body) throw new Error('no document');
    const title = doc.title;
    // Images: lazy ones would not load in a short frame, so ask for them now and wait.
    const images = [];
    for (const img of Array.from(doc.images)) {
      img.loading = 'eager';
      let decoded = true, why = '';
      try { await withTimeout(img.decode(), 10000); } catch (e) { decoded = false; why = String(e); }
      images.push({src: img.getAttribute('src'), decoded, why,
                   naturalWidth: img.naturalWidth, naturalHeight: img.naturalHeight});
    }
    // Math and fonts.
    await withTimeout(doc.fonts.ready, 10000);
    const katex = doc.querySelectorAll('.katex');
    const katexErrors = doc.querySelectorAll('.katex-error').length;
    let katexFont = null;
    if (katex.length) katexFont = win.getComputedStyle(katex[0]).fontFamily;
    const fonts = [];
    doc.fonts.forEach(f => { if (/KaTeX/.test(f.family) && f.status !== 'unloaded') fonts.push(f.family + ':' + f.status); });
    // Raw `$$` in text a reader sees (outside code, scripts and rendered math).
    const rawMath = [];
    const walker = doc.createTreeWalker(doc.body, NodeFilter.SHOW_TEXT);
    for (let n = walker.nextNode(); n; n = walker.nextNode()) {
      if (n.parentElement && n.parentElement.closest('code, pre, script, style, .katex, noscript')) continue;
      if (n.nodeValue.includes('$$')) rawMath.push(n.nodeValue.trim().slice(0, 80));
    }
    // Overflow: an element that ends right of the content column must sit in a box inside the
    // column that scrolls sideways; otherwise it is cut off (the page clips at the column).
    const main = doc.querySelector('main');
    const overflow = [];
    const offenders = [];  // [element, description]: reported innermost first, below
    let pageWidth = 0;
    if (main) {
      const mainRight = main.getBoundingClientRect().right;
      const describe = el => {
        const cls = (el.getAttribute('class') || '').split(/\s+/).filter(Boolean).slice(0, 2).join('.');
        const text = (el.textContent || el.getAttribute('src') || '').trim().replace(/\s+/g, ' ').slice(0, 60);
        return el.tagName.toLowerCase() + (cls ? '.' + cls : '') + ' "' + text + '"';
      };
      const scrolls = el => {
        const ox = win.getComputedStyle(el).overflowX;
        return ox === 'auto' || ox === 'scroll';
      };
      const selector = 'table, .table-wrapper, .katex-display, .katex, img, figure, pre, p, li, h1, h2, h3, h4, blockquote, details, .footnote-definition';
      for (const el of main.querySelectorAll(selector)) {
        const r = el.getBoundingClientRect();
        if (r.width === 0 && r.height === 0) continue;  // not rendered (a closed <details>)
        let scroller = null;
        for (let a = el.parentElement; a && a !== main; a = a.parentElement) {
          if (scrolls(a)) { scroller = a; break; }
        }
        if (scroller) {
          const sr = scroller.getBoundingClientRect();
          if (sr.right > mainRight + 1) offenders.push([scroller, describe(scroller) + ' (a scrolling box) ends ' + Math.round(sr.right - mainRight) + ' px right of the column']);
          continue;
        }
        // A block's own box ends at the column; what spills out of it shows in scrollWidth.
        const right = Math.max(r.right, r.left + el.scrollWidth);
        if (right > mainRight + 1 && !scrolls(el)) {
          offenders.push([el, describe(el) + ' ends ' + Math.round(right - mainRight) + ' px right of the column, with no scroll bar']);
        }
      }
      // Nothing wider than its column, scrolling included: a table, a display equation or a
      // figure whose content is wider than its box needs its scroll bar, and fails too.
      for (const el of main.querySelectorAll('.table-wrapper, .katex-display, figure')) {
        const r = el.getBoundingClientRect();
        if (r.width === 0 && r.height === 0) continue;
        if (el.scrollWidth > el.clientWidth + 1) {
          offenders.push([el, describe(el) + ' is ' + el.scrollWidth + ' px wide in a ' + el.clientWidth +
                              ' px column: it needs horizontal scrolling']);
        }
      }
      // An element that overflows because a child does is not reported again.
      const seen = new Set();
      for (const [el, what] of offenders) {
        if (seen.has(what)) continue;
        if (offenders.some(([other]) => other !== el && el.contains(other))) continue;
        seen.add(what);
        overflow.push(what);
      }
      pageWidth = doc.documentElement.scrollWidth;
    }
    // Links to CSV files: each must answer with a non-empty file.
    const csv = [];
    for (const a of Array.from(doc.querySelectorAll('main a[href$=".csv"]'))) {
      const url = new URL(a.getAttribute('href'), doc.baseURI).href;
      let status = 0, bytes = 0;
      try { const r = await fetch(url); status = r.status; bytes = (await r.text()).length; } catch (e) { status = -1; }
      csv.push({href: a.getAttribute('href'), status, bytes});
    }
    // The opening page's counts, and whether each is on the first screen.
    const counts = Array.from(doc.querySelectorAll('.count')).map(c => ({
      config: c.dataset.config, kind: c.dataset.kind, text: c.textContent.trim(),
      top: Math.round(c.getBoundingClientRect().top)}));
    // Anything fetched from elsewhere.
    const foreign = win.performance.getEntriesByType('resource')
      .map(e => e.name).filter(u => !u.startsWith(location.origin));
    out.textContent = JSON.stringify({ok: true, title, images, katex: katex.length, katexErrors,
                                      katexFont, fonts, rawMath, foreign, overflow, pageWidth,
                                      viewWidth: win.innerWidth, viewHeight: win.innerHeight,
                                      csv, counts});
  } catch (e) {
    out.textContent = JSON.stringify({ok: false, error: String(e)});
  }
})();
</script>
</body></html>
"""

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-default-apps", "--disable-extensions", "--mute-audio", "--hide-scrollbars",
    "--window-size=1320,1000",
]


class Handler(http.server.SimpleHTTPRequestHandler):
    def do_GET(self):
        if self.path.split("?")[0] == HARNESS_PATH:
            body = HARNESS.encode()
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)
            return
        super().do_GET()

    def log_message(self, *args):
        pass


def chapters(src_dir):
    """The chapter files of SUMMARY.md, in order, as (markdown path, html path)."""
    with open(os.path.join(src_dir, "SUMMARY.md"), encoding="utf-8") as f:
        summary = f.read()
    result = []
    for target in re.findall(r"\]\(([^)\s]+\.md)\)", summary):
        result.append((target, target[:-3] + ".html"))
    return result


def count_math(md_text):
    """Number of `$$…$$` and `$…$` expressions in Markdown, ignoring code, comments and `\\$`."""
    text = re.sub(r"<!--.*?-->", "", md_text, flags=re.S)
    text = re.sub(r"^(```|~~~).*?^\1[^\n]*$", "", text, flags=re.S | re.M)  # fenced code
    text = re.sub(r"(`+).+?\1", "", text, flags=re.S)  # inline code
    text = text.replace("\\$", "")
    display = re.findall(r"\$\$.+?\$\$", text, flags=re.S)
    text = re.sub(r"\$\$.+?\$\$", "", text, flags=re.S)
    inline = re.findall(r"\$[^$\n]+?\$", text)
    return len(display) + len(inline)


def run_chromium(chromium, url, timeout_s):
    profile = tempfile.mkdtemp(prefix="book-check-chromium-")
    try:
        cmd = [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}",
               "--virtual-time-budget=30000", "--dump-dom", url]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
        m = re.search(r'<pre id="book-check-result">(.*?)</pre>', proc.stdout, flags=re.S)
        if not m:
            tail = (proc.stderr or "").strip().splitlines()[-3:]
            return {"ok": False, "error": f"no verdict from chromium (exit {proc.returncode}): {' | '.join(tail)}"}
        try:
            return json.loads(html.unescape(m.group(1)))
        except json.JSONDecodeError:
            return {"ok": False, "error": f"verdict not JSON: {m.group(1)[:120]}"}
    except subprocess.TimeoutExpired:
        return {"ok": False, "error": f"chromium did not finish in {timeout_s} s"}
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def expected_counts_from(headline_csv):
    """The opening page's counts as data/headline.csv implies them: for each configuration, the
    claims with a paper value, by kind (predictions include the sweep ends and `beyond`; the
    calibration target counts with what is computed from it alone), as (reproduced, of). A
    claim (the `claim` column: the three thrust signs at the check angle are one) counts once,
    and is reproduced when every number of it is."""
    slot = {"prediction": "prediction", "sweep_end": "prediction", "beyond": "prediction",
            "calibrated": "calibrated", "from_calibration": "calibrated", "derived": "derived",
            "selected": "selected"}
    counts, claims = {}, {}
    with open(headline_csv, encoding="utf-8", newline="") as f:
        for row in csv.DictReader(f):
            kind = slot[row["kind"]]
            for k in ("prediction", "selected", "calibrated", "derived"):
                counts.setdefault((row["config"], k), [0, 0])
            if row["paper"] == "":
                continue
            key = (row["config"], kind, row["claim"])
            claims[key] = claims.get(key, True) and row["reproduced"] == "yes"
    for (config, kind, _), ok in claims.items():
        counts[(config, kind)][1] += 1
        counts[(config, kind)][0] += int(ok)
    return {k: tuple(v) for k, v in counts.items()}


def judge(verdict, expected_math, expected_counts=None):
    """List of failure reasons (empty: pass) and a short summary of what was seen."""
    if not verdict.get("ok"):
        return [verdict.get("error", "unknown error")], ""
    failures = []
    images = verdict["images"]
    for img in images:
        if not img["decoded"] or img["naturalWidth"] <= 0:
            failures.append(f"image {img['src']} did not load (naturalWidth {img['naturalWidth']})")
    n_katex = verdict["katex"]
    if expected_math and n_katex == 0:
        failures.append(f"source has {expected_math} math expression(s) but no KaTeX was rendered")
    elif n_katex < expected_math:
        failures.append(f"source has {expected_math} math expression(s), page has only {n_katex} rendered")
    if verdict["katexErrors"]:
        failures.append(f"{verdict['katexErrors']} KaTeX error(s)")
    for raw in verdict["rawMath"]:
        failures.append(f"raw `$$` in the text: {raw!r}")
    if n_katex and "KaTeX_Main" not in (verdict["katexFont"] or ""):
        failures.append(f"KaTeX stylesheet not applied (font-family {verdict['katexFont']!r})")
    bad_fonts = [f for f in verdict["fonts"] if not f.endswith(":loaded")]
    if bad_fonts:
        failures.append(f"KaTeX fonts not loaded: {', '.join(bad_fonts)}")
    if n_katex and not verdict["fonts"]:
        failures.append("no KaTeX font was loaded")
    for url in verdict["foreign"]:
        failures.append(f"fetched from another origin: {url}")
    for o in verdict["overflow"]:
        failures.append(f"overflow: {o}")
    if verdict["pageWidth"] > verdict["viewWidth"] + 1:
        failures.append(f"the page is {verdict['pageWidth']} px wide in a {verdict['viewWidth']} px window")
    for c in verdict["csv"]:
        if c["status"] != 200 or c["bytes"] == 0:
            failures.append(f"CSV link {c['href']} does not resolve (status {c['status']}, {c['bytes']} bytes)")
    if expected_counts is not None:
        shown = {(c["config"], c["kind"]): c for c in verdict["counts"]}
        for key, (reproduced, of) in sorted(expected_counts.items()):
            c = shown.get(key)
            want = f"{reproduced} of {of}"
            if c is None:
                failures.append(f"first page shows no count for {key[0]} {key[1]} (data/headline.csv: {want})")
            elif c["text"] != want:
                failures.append(f"first page shows {c['text']!r} for {key[0]} {key[1]}, data/headline.csv implies {want!r}")
            elif c["top"] > verdict["viewHeight"]:
                failures.append(f"the count for {key[0]} {key[1]} is below the first screen (top {c['top']} px)")
    summary = (f"{len(images)} image(s), {n_katex} math (source {expected_math}), "
               f"{len(verdict['fonts'])} KaTeX font(s), {len(verdict['csv'])} CSV link(s), no overflow")
    if expected_counts is not None:
        summary += f", {len(expected_counts)} count(s) as in headline.csv"
    return failures, summary


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--src", required=True, help="the book's source directory (book/src)")
    ap.add_argument("--html", required=True, help="the rendered HTML directory")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument("--timeout", type=int, default=90, help="seconds per chapter")
    ap.add_argument("--headline", help="data/headline.csv: the counts the first page must show")
    ap.add_argument("--widths", default="1280,800", help="window widths in px, comma-separated")
    args = ap.parse_args()

    if not os.path.isfile(os.path.join(args.html, "index.html")):
        print(f"book-check: FAIL no rendered book in {args.html} (run `make book` first)")
        return 1
    if not shutil.which(args.chromium):
        print(f"book-check: FAIL chromium not found ({args.chromium})")
        return 1

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Handler, directory=os.path.abspath(args.html)))
    port = server.server_address[1]
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    pages = chapters(args.src)
    expected_math = {}
    for md, page in pages:
        with open(os.path.join(args.src, md), encoding="utf-8") as f:
            expected_math[page] = count_math(f.read())
    first_page = pages[0][1] if pages else None
    counts = expected_counts_from(args.headline) if args.headline else None
    pages.append((None, "print.html"))  # all chapters on one page
    expected_math["print.html"] = sum(expected_math.values())
    widths = [int(w) for w in args.widths.split(",") if w.strip()]
    n_failed, n_runs = 0, 0
    try:
        for width in widths:
            for _md, page in pages:
                expected = expected_math[page]
                start = time.monotonic()
                url = f"http://127.0.0.1:{port}{HARNESS_PATH}?page={page}&width={width}&height=900"
                verdict = run_chromium(args.chromium, url, args.timeout)
                failures, summary = judge(verdict, expected, counts if page == first_page else None)
                seconds = time.monotonic() - start
                n_runs += 1
                if failures:
                    n_failed += 1
                    print(f"book-check: FAIL {page} at {width} px ({seconds:.1f} s)")
                    for why in failures:
                        print(f"    - {why}")
                else:
                    print(f"book-check: PASS {page} at {width} px: {summary} ({seconds:.1f} s)")
    finally:
        server.shutdown()
        server.server_close()
    verdict = "ok" if n_failed == 0 else "FAIL"
    print(f"book-check: {verdict}: {n_runs - n_failed} of {n_runs} page views pass "
          f"({len(pages)} pages at {', '.join(str(w) for w in widths)} px)")
    return 1 if n_failed else 0


if __name__ == "__main__":
    sys.exit(main())
