# Makefile fragment for the book: the top-level Makefile does `include book/book.mk`.
# Paths are relative to the repository root (where make runs).
#
#   make book-tools  install the pinned mdBook tools with cargo, unless already at that version
#   make book        copy figures/ and data/*.csv into the book, build it, stamp each page with the
#                    version and commit (scripts/stamp-book.py), and fail on any build warning,
#                    broken include, missing image, broken internal link, unlabelled listing or
#                    thin bibliography (scripts/book-static-check.py)
#   make book-check  build, then load every chapter in headless Chromium at 1280 and 800 px and
#                    measure: images loaded, math rendered, nothing overflows its container without
#                    a scroll bar, every CSV link answers, the first page shows the counts that
#                    data/headline.csv implies (scripts/book-browser-check.py); installs Debian's chromium
#                    if it is absent
#
# Needs cargo, python3 (standard library only) and, for book-check, apt-get (as root, or sudo).

# Pinned tool versions.
# - mdbook 0.5.3, not 0.5.4: mdbook-katex 0.10.0 (--locked) is built against mdbook 0.5.3 and logs
#   a WARN when another mdbook calls it, and a WARN fails `make book`.
# - mdbook-katex 0.10.0 renders with KaTeX 0.16.4: the stylesheet and fonts vendored in
#   book/src/katex/ must be of that same KaTeX release (see book/src/katex/README.md).
# - No mdbook-linkcheck2: scripts/book-static-check.py checks every local link, image and fragment itself,
#   and linkcheck2 took the longest of the three installs on this 2-core machine.
MDBOOK_VERSION            ?= 0.5.3
MDBOOK_KATEX_VERSION      ?= 0.10.0

# cargo installs into $CARGO_HOME/bin (default ~/.cargo/bin); the book's tools are run from there,
# ahead of any other mdbook on PATH, and mdbook finds its preprocessor and backend there.
BOOK_CARGO_BIN ?= $(or $(CARGO_INSTALL_ROOT),$(CARGO_HOME),$(HOME)/.cargo)/bin
BOOK_PATH      := $(BOOK_CARGO_BIN):$(PATH)

BOOK_SRC  := book/src
BOOK_OUT  := book/book
BOOK_HTML := $(BOOK_OUT)
BOOK_LOG  := book/build.log

.PHONY: book-tools book book-check

# $(call book_tool,NAME,VERSION): install crate NAME at VERSION unless `NAME --version` already
# reports exactly that version.
define book_tool
	@if "$(BOOK_CARGO_BIN)/$(1)" --version 2>/dev/null | grep -Eq '(^|[ v])$(subst .,\.,$(2))([^0-9.]|$$)'; then \
	  echo "book-tools: $(1) $(2) is installed"; \
	else \
	  echo "book-tools: installing $(1) $(2) (cargo install, a few minutes)"; \
	  cargo install --locked --version $(2) $(1) || exit 1; \
	fi
endef

book-tools:
	$(call book_tool,mdbook,$(MDBOOK_VERSION))
	$(call book_tool,mdbook-katex,$(MDBOOK_KATEX_VERSION))

book: book-tools
	@rm -rf $(BOOK_OUT) $(BOOK_SRC)/figures $(BOOK_SRC)/data && mkdir -p $(BOOK_SRC)/figures $(BOOK_SRC)/data
	@if [ -d figures ]; then \
	  find figures -maxdepth 1 -type f \( -name '*.svg' -o -name '*.png' \) -exec cp {} $(BOOK_SRC)/figures/ \; ; \
	fi
	@# The data behind the figures, so that each caption's CSV link resolves in the built book.
	@if [ -d data ]; then find data -maxdepth 1 -type f \( -name '*.csv' -o -name '*.svg' -o -name '*.png' \) -exec cp {} $(BOOK_SRC)/data/ \; ; fi
	@# The "How to cite" block of the reproduce page, from CITATION.cff (checked as well).
	@python3 scripts/check-citation.py --cff CITATION.cff --cargo Cargo.toml --markdown $(BOOK_SRC)/generated/citation.md
	@echo "book: mdbook build book (log in $(BOOK_LOG))"
	@status=0; PATH="$(BOOK_PATH)" RUST_BACKTRACE=0 mdbook build book > $(BOOK_LOG) 2>&1 || status=$$?; \
	  cat $(BOOK_LOG); \
	  if [ $$status -ne 0 ]; then echo "book: mdbook build failed (exit $$status)"; exit $$status; fi
	@python3 scripts/stamp-book.py --html $(BOOK_HTML) --cargo Cargo.toml --mdbook-version $(MDBOOK_VERSION)
	@python3 scripts/book-static-check.py --src $(BOOK_SRC) --html $(BOOK_HTML) --log $(BOOK_LOG)

book-check: book
	@if ! command -v chromium > /dev/null 2>&1; then \
	  echo "book-check: installing Debian's chromium"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update && $$SUDO apt-get install -y chromium || exit 1; \
	fi
	@python3 scripts/book-browser-check.py --src $(BOOK_SRC) --html $(BOOK_HTML) --headline data/headline.csv --widths 1280,800
