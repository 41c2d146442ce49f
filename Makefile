# `make test` runs every test: the Rust workspace (unit, integration, property
# and doc tests) and the Python suite against a freshly built wheel.
PYTHON ?= python3
# Extras installed with the wheel (CI adds `distributed`: Ray and Dask, for the sweep tests).
EXTRAS ?= test

.PHONY: test install probe
test: install
	cargo test --workspace --exclude aes-py
	$(PYTHON) -m pytest -q

install:
	$(PYTHON) -m pip install --quiet '.[$(EXTRAS)]'

# ECU-style no_std build probe (see probe/no-std/Cargo.toml).
probe:
	cd probe/no-std && cargo build --release
