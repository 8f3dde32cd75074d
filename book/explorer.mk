# Makefile fragment of the book's explorer (chapter "Explore the wing"): the top-level Makefile
# does `include book/explorer.mk` (after book/book.mk). Paths are relative to the repository root.
#
#   make explorer-module  build the model's WebAssembly module (crate src/explorer) and embed it as
#                         base64 in book/src/explorer/module.js; a prerequisite of `make figures`
#                         (the module is a committed output, checked by `make test`)
#   make explorer-check   drive the explorer in headless Chromium from file:// at a set of operating
#                         points and compare every number shown with `piezowing --json`; time each
#                         redraw; take screenshots; a prerequisite of `make book-check`
#
# Needs the wasm32 target and the pinned compiler (installed with rustup where it can download),
# and python3; without them the committed module is kept if it is fresh (see explorer-module).

EXPLORER_TARGET := wasm32-unknown-unknown
# The module's bytes depend on the compiler, so the committed module is built by this one; if the
# active rustc is another, rustup installs this one (minimal profile) and the build uses it.
EXPLORER_RUSTC ?= 1.95.0
EXPLORER_TARGET_DIR := $(abspath $(TARGET_DIR))/explorer-wasm
EXPLORER_WASM := $(EXPLORER_TARGET_DIR)/$(EXPLORER_TARGET)/wasm/piezowing_explorer.wasm
EXPLORER_MODULE := book/src/explorer/module.js
EXPLORER_SHOTS := $(abspath $(TARGET_DIR))/explorer-check
EXPLORER_CARGO_HOME := $(abspath $(or $(CARGO_HOME),$(HOME)/.cargo))
# No build path in the module: the checkout, cargo's home (registry sources) and the target
# folder (build-script outputs) are remapped; the last matching prefix wins, so the target
# folder is last (it may lie inside the checkout). CARGO_ENCODED_RUSTFLAGS separates flags by
# the unit separator (0x1f), so a path with spaces stays one flag.
EXPLORER_US := $(shell printf '\037')
EXPLORER_RUSTFLAGS := --remap-path-prefix=$(abspath .)=/piezowing$(EXPLORER_US)--remap-path-prefix=$(EXPLORER_CARGO_HOME)=/cargo$(EXPLORER_US)--remap-path-prefix=$(EXPLORER_TARGET_DIR)=/target

.PHONY: explorer-module explorer-check

figures: explorer-module
book-check: explorer-check

# What the module is built from: its digest is recorded in the module's header.
EXPLORER_SOURCES := Cargo.toml Cargo.lock src/model src/core src/explorer data/params
EXPLORER_KEEP := python3 scripts/embed-wasm.py --check --out $(EXPLORER_MODULE) --sources $(EXPLORER_SOURCES)

# Where the pinned compiler or the wasm32 target cannot be had (a machine whose rustup cannot
# download), the committed module is kept if it is the build of the current sources, and the
# run fails if it is stale.
# The committed module that is the build of the current sources is kept without building (or
# downloading) anything; `make explorer-module FORCE_EXPLORER=1` rebuilds it all the same.
explorer-module:
	@if [ -z "$(FORCE_EXPLORER)" ] && $(EXPLORER_KEEP) 2>/dev/null; then exit 0; fi; \
	toolchain=; \
	if rustc --version | grep -q '^rustc $(subst .,\.,$(EXPLORER_RUSTC)) '; then :; \
	elif command -v rustup > /dev/null && { echo "explorer-module: rustc $(EXPLORER_RUSTC) builds the committed module (active: $$(rustc --version)); installing it with rustup"; \
	  rustup toolchain install $(EXPLORER_RUSTC) --profile minimal --target $(EXPLORER_TARGET); }; then toolchain=+$(EXPLORER_RUSTC); \
	else echo "explorer-module: no rustc $(EXPLORER_RUSTC) here (active: $$(rustc --version))"; exec $(EXPLORER_KEEP); fi; \
	if [ ! -d "$$(rustc $$toolchain --print sysroot)/lib/rustlib/$(EXPLORER_TARGET)" ]; then \
	  if ! { command -v rustup > /dev/null && rustup target add $(EXPLORER_TARGET) $${toolchain:+--toolchain $(EXPLORER_RUSTC)}; }; then \
	    echo "explorer-module: the $(EXPLORER_TARGET) target cannot be installed here"; exec $(EXPLORER_KEEP); fi; \
	fi; \
	CARGO_ENCODED_RUSTFLAGS='$(EXPLORER_RUSTFLAGS)' cargo $$toolchain build --locked -p piezowing-explorer \
	  --target $(EXPLORER_TARGET) --profile wasm --target-dir $(EXPLORER_TARGET_DIR) || exit 1; \
	python3 scripts/embed-wasm.py --wasm $(EXPLORER_WASM) --out $(EXPLORER_MODULE) --rustc "$$(rustc $$toolchain --version)" --sources $(EXPLORER_SOURCES)

explorer-check: book build
	@if ! command -v chromium > /dev/null 2>&1; then \
	  echo "explorer-check: installing Debian's chromium"; \
	  if [ "$$(id -u)" -eq 0 ]; then SUDO=; else SUDO=sudo; fi; \
	  $$SUDO apt-get update && $$SUDO apt-get install -y chromium || exit 1; \
	fi
	@python3 scripts/explorer-check.py --html $(BOOK_HTML) --bin $(PIEZOWING) --screenshots $(EXPLORER_SHOTS)
