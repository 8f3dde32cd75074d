#!/usr/bin/env python3
"""Static checks of the mdBook build (python3 standard library only).

mdBook 0.5 exits 0 in several broken situations, so `make book` runs this after `mdbook build`:

1. the build log has no ERROR or WARN line (a missing include file only logs an ERROR);
2. every `{{#include FILE}}` / `{{#include FILE:ANCHOR}}` (and `#rustdoc_include`) in book/src names
   a file that exists and, for a named anchor, a non-empty `ANCHOR: name` ... `ANCHOR_END: name`
   region in it (a missing anchor silently renders an empty code block);
3. in the rendered HTML: no empty code block; every local link, image, script and stylesheet target
   exists (and every `#fragment` names an id on the target page); every `url()` / `@import` in a
   local stylesheet exists (this is how the offline KaTeX fonts are checked); no KaTeX error and
   no raw `$$` left in the text;
4. every listing of the crate's code (a `{{#include ../../src/FILE:ANCHOR}}` in a code block) is
   labelled, in the line before its code block, with its file and anchor;
5. the bibliography (bibliography.md) has at least MIN_LINKED_WORKS entries with a DOI or a
   stable link, and every entry (`<a id="…">`) is cited from some other page.

Usage: book-static-check.py --src book/src --html book/book/html [--log build.log]
Prints one line per problem and a summary; exits 1 if there is any problem.
"""

import argparse
import html
import html.parser
import os
import re
import sys
import urllib.parse

# `{{#include path}}`, `{{#include path:anchor}}`, `{{#include path:10:20}}`; `\{{#include` is the
# escaped (literal) form and is skipped.
INCLUDE_RE = re.compile(r"(?<!\\)\{\{\s*#(include|rustdoc_include)\s+([^}\s]+)\s*\}\}")
LOG_RE = re.compile(r"\b(ERROR|WARN|WARNING)\b")
ANSI_RE = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
CSS_URL_RE = re.compile(r"""url\(\s*(['"]?)([^'")]+)\1\s*\)|@import\s+(['"])([^'"]+)\3""")


class Problems:
    def __init__(self):
        self.items = []

    def add(self, where, what):
        item = f"{where}: {what}"
        if item not in self.items:  # e.g. one image shown twice on a line
            self.items.append(item)


def check_log(log_path, problems):
    with open(log_path, encoding="utf-8", errors="replace") as f:
        for n, line in enumerate(f, 1):
            line = ANSI_RE.sub("", line.rstrip("\n"))
            if LOG_RE.search(line):
                problems.add(f"{log_path}:{n}", f"mdbook logged: {line.strip()}")


def anchor_lines(lines, anchor):
    """Return the lines between ANCHOR: anchor and ANCHOR_END: anchor, or None if not found."""
    start_re = re.compile(r"ANCHOR:\s*" + re.escape(anchor) + r"\b")
    end_re = re.compile(r"ANCHOR_END:\s*" + re.escape(anchor) + r"\b")
    body, inside, found = [], False, False
    for line in lines:
        if not inside and start_re.search(line):
            inside, found = True, True
            continue
        if inside and end_re.search(line):
            return body
        if inside and "ANCHOR:" not in line and "ANCHOR_END:" not in line:
            body.append(line)
    return body if found else None  # mdBook accepts an anchor left open to the end of the file


LISTING_RE = re.compile(r"^```[^\n]*\n\{\{#include \.\./\.\./(src/[^:}]+):([^}]+)\}\}\n```", re.M)

#: Works of the bibliography that must carry a DOI or a stable link.
MIN_LINKED_WORKS = 8


def markdown_sources(src_dir, recursive=False):
    """(path, text) of the book's Markdown sources, in sorted order: the chapters in `src_dir`,
    and with `recursive` the files under it too (the generated fragments)."""
    if recursive:
        paths = sorted(os.path.join(root, n) for root, _dirs, files in os.walk(src_dir)
                       for n in files if n.endswith(".md"))
    else:
        paths = [os.path.join(src_dir, n) for n in sorted(os.listdir(src_dir)) if n.endswith(".md")]
    for path in paths:
        with open(path, encoding="utf-8") as f:
            yield path, f.read()


def check_listings(src_dir, problems):
    """Every listing names its file and anchor just before its code block (or in the summary of
    the <details> that folds it)."""
    count = 0
    for path, text in markdown_sources(src_dir):
        for m in LISTING_RE.finditer(text):
            count += 1
            before = text[:m.start()].rstrip().splitlines()
            label = before[-1] if before else ""
            if m.group(1) not in label or m.group(2) not in label:
                line_no = text.count("\n", 0, m.start()) + 1
                problems.add(f"{os.path.relpath(path)}:{line_no}",
                             f"listing {m.group(1)}:{m.group(2)} is not labelled with its file and anchor")
    return count


def check_bibliography(src_dir, problems):
    """At least MIN_LINKED_WORKS entries with a DOI or link; every entry cited elsewhere."""
    path = os.path.join(src_dir, "bibliography.md")
    if not os.path.isfile(path):
        problems.add(src_dir, "no bibliography.md")
        return 0
    with open(path, encoding="utf-8") as f:
        text = f.read()
    entries = re.split(r"\n(?=- <a id=)", text)
    ids, linked = [], 0
    for e in entries:
        m = re.match(r'- <a id="([^"]+)"></a>', e)
        if not m:
            continue
        ids.append(m.group(1))
        if re.search(r"https://doi\.org/|<https?://[^>]+>|\]\(https?://", e):
            linked += 1
    if linked < MIN_LINKED_WORKS:
        problems.add(os.path.relpath(path), f"only {linked} work(s) with a DOI or a stable link (need {MIN_LINKED_WORKS})")
    cited = set()
    for chapter, text in markdown_sources(src_dir):
        if os.path.basename(chapter) != "bibliography.md":
            cited.update(re.findall(r"bibliography\.md#([A-Za-z0-9_-]+)", text))
    for i in ids:
        if i not in cited:
            problems.add(os.path.relpath(path), f"entry `{i}` is cited from no chapter")
    for c in sorted(cited - set(ids)):
        problems.add(os.path.relpath(path), f"a chapter cites `{c}`, which is not an entry")
    return len(ids)


def check_includes(src_dir, problems):
    count = 0
    for md_path, text in markdown_sources(src_dir, recursive=True):
        root = os.path.dirname(md_path)
        for m in INCLUDE_RE.finditer(text):
            count += 1
            line_no = text.count("\n", 0, m.start()) + 1
            where = f"{os.path.relpath(md_path)}:{line_no}"
            arg = m.group(2)
            path, _, selector = arg.partition(":")
            target = os.path.normpath(os.path.join(root, path))
            if not os.path.isfile(target):
                problems.add(where, f"{{{{#{m.group(1)} {arg}}}}}: file {os.path.relpath(target)} does not exist")
                continue
            if not selector or re.fullmatch(r"[0-9]*(:[0-9]*)?", selector):
                continue  # whole file or a line range
            anchor = selector.split(":")[0]
            with open(target, encoding="utf-8", errors="replace") as f:
                body = anchor_lines(f.read().splitlines(), anchor)
            if body is None:
                problems.add(where, f"{{{{#{m.group(1)} {arg}}}}}: no `ANCHOR: {anchor}` in {os.path.relpath(target)}")
            elif not any(line.strip() for line in body):
                problems.add(where, f"{{{{#{m.group(1)} {arg}}}}}: anchor `{anchor}` in {os.path.relpath(target)} is empty")
    return count


class PageParser(html.parser.HTMLParser):
    """Collects ids, outgoing references, code-block texts and visible text of one page."""

    REF_ATTRS = {
        "a": "href", "area": "href", "link": "href", "img": "src", "script": "src",
        "source": "src", "video": "src", "audio": "src", "iframe": "src", "embed": "src",
        "object": "data",
    }
    INVISIBLE = {"script", "style", "code", "pre", "title", "template", "noscript"}

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.ids = set()
        self.refs = []  # (tag, url, line)
        self.stylesheets = []
        self.code_blocks = []  # [line, text] of <pre><code>
        self.text_chunks = []  # (line, text) outside code/pre/script/style
        self.katex_errors = 0
        self.katex_count = 0
        self._stack = []
        self._pre_depth = 0
        self._code_in_pre = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag not in ("br", "img", "meta", "link", "input", "hr", "source", "col", "area", "embed", "wbr"):
            self._stack.append(tag)
        for key in ("id", "name"):
            if a.get(key) and (key == "id" or tag == "a"):
                self.ids.add(a[key])
        classes = (a.get("class") or "").split()
        if "katex-error" in classes:
            self.katex_errors += 1
        if "katex" in classes:
            self.katex_count += 1
        attr = self.REF_ATTRS.get(tag)
        if attr and a.get(attr):
            self.refs.append((tag, a[attr], self.getpos()[0]))
        if tag == "img" and a.get("srcset"):
            for part in a["srcset"].split(","):
                if part.strip():
                    self.refs.append(("img", part.split()[0], self.getpos()[0]))
        if tag == "link" and "stylesheet" in (a.get("rel") or "").split() and a.get("href"):
            self.stylesheets.append(a["href"])
        if tag == "pre":
            self._pre_depth += 1
        if tag == "code" and self._pre_depth and self._code_in_pre is None:
            self._code_in_pre = [self.getpos()[0], ""]

    def handle_endtag(self, tag):
        if tag == "code" and self._code_in_pre is not None:
            self.code_blocks.append(self._code_in_pre)
            self._code_in_pre = None
        if tag == "pre":
            self._pre_depth = max(0, self._pre_depth - 1)
        if tag in self._stack:
            while self._stack and self._stack.pop() != tag:
                pass

    def handle_data(self, data):
        if self._code_in_pre is not None:
            self._code_in_pre[1] += data
        if not any(t in self.INVISIBLE for t in self._stack):
            self.text_chunks.append((self.getpos()[0], data))


def local_target(page_path, url, html_root):
    """Return (file path, fragment) for a local URL, or None for an external one."""
    parts = urllib.parse.urlsplit(url)
    if parts.scheme or parts.netloc or url.startswith("//"):
        return None
    path = urllib.parse.unquote(parts.path)
    if path == "":
        target = page_path
    elif path.startswith("/"):
        target = os.path.join(html_root, path.lstrip("/"))
    else:
        target = os.path.join(os.path.dirname(page_path), path)
    target = os.path.normpath(target)
    if os.path.isdir(target):
        target = os.path.join(target, "index.html")
    return target, urllib.parse.unquote(parts.fragment)


def check_css(css_path, problems, seen):
    if css_path in seen:
        return
    seen.add(css_path)
    with open(css_path, encoding="utf-8", errors="replace") as f:
        css = f.read()
    for m in CSS_URL_RE.finditer(css):
        url = m.group(2) or m.group(4)
        if url.startswith("data:"):
            continue
        parts = urllib.parse.urlsplit(url)
        if parts.scheme or parts.netloc:
            problems.add(os.path.relpath(css_path), f"stylesheet loads an external resource: {url}")
            continue
        target = os.path.normpath(os.path.join(os.path.dirname(css_path), urllib.parse.unquote(parts.path)))
        if not os.path.isfile(target):
            problems.add(os.path.relpath(css_path), f"stylesheet references missing {url}")
        elif target.endswith(".css"):
            check_css(target, problems, seen)


def check_html(html_root, problems):
    pages = {}
    for root, _dirs, files in os.walk(html_root):
        for name in files:
            if name.endswith(".html"):
                path = os.path.normpath(os.path.join(root, name))
                parser = PageParser()
                with open(path, encoding="utf-8", errors="replace") as f:
                    parser.feed(f.read())
                pages[path] = parser
    if not pages:
        problems.add(html_root, "no HTML page was rendered")
        return 0
    css_seen = set()
    for path, page in sorted(pages.items()):
        rel = os.path.relpath(path)
        if os.path.basename(path) == "404.html":
            continue  # its links are absolute to the site root that a web server maps
        for line, text in page.code_blocks:
            if not text.strip():
                problems.add(f"{rel}:{line}", "empty code block (an {{#include}} that matched nothing?)")
        for tag, url, line in page.refs:
            if url.startswith(("mailto:", "javascript:", "data:", "tel:")):
                continue
            resolved = local_target(path, url, html_root)
            if resolved is None:
                if tag in ("img", "script", "source", "link"):
                    problems.add(f"{rel}:{line}", f"<{tag}> loads an external resource {url} (the book must read offline)")
                continue
            target, fragment = resolved
            if not os.path.isfile(target):
                kind = "image" if tag == "img" else f"<{tag}> target"
                problems.add(f"{rel}:{line}", f"{kind} {url} does not exist ({os.path.relpath(target)})")
                continue
            if tag == "img" and os.path.getsize(target) == 0:
                problems.add(f"{rel}:{line}", f"image {url} is an empty file")
            if fragment and target.endswith(".html"):
                target_page = pages.get(target)
                if target_page is not None and fragment not in target_page.ids:
                    problems.add(f"{rel}:{line}", f"link {url}: no id `{fragment}` in {os.path.relpath(target)}")
        for href in page.stylesheets:
            resolved = local_target(path, href, html_root)
            if resolved and os.path.isfile(resolved[0]):
                check_css(resolved[0], problems, css_seen)
        if page.katex_errors:
            problems.add(rel, f"{page.katex_errors} KaTeX error(s) rendered")
        for line, text in page.text_chunks:
            if "$$" in text:
                problems.add(f"{rel}:{line}", f"raw `$$` left in the text: {html.escape(text.strip()[:80])}")
    return len(pages)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--src", required=True, help="the book's source directory (book/src)")
    ap.add_argument("--html", required=True, help="the rendered HTML directory")
    ap.add_argument("--log", help="the captured log of `mdbook build`")
    args = ap.parse_args()

    problems = Problems()
    if args.log:
        check_log(args.log, problems)
    n_includes = check_includes(args.src, problems)
    n_listings = check_listings(args.src, problems)
    n_works = check_bibliography(args.src, problems)
    n_pages = check_html(args.html, problems)
    for item in problems.items:
        print(f"check-book: FAIL {item}")
    status = "FAIL" if problems.items else "ok"
    print(f"check-book: {status}: {len(problems.items)} problem(s); {n_includes} include(s), "
          f"{n_listings} listing(s), {n_works} cited work(s), {n_pages} page(s) checked")
    return 1 if problems.items else 0


if __name__ == "__main__":
    sys.exit(main())
