# `make test` runs every test: the Rust workspace (unit, integration, property
# and doc tests) and the Python suite against a freshly built wheel.
PYTHON ?= python3
# Extras installed with the wheel (CI adds `distributed`: Ray and Dask, for the sweep tests).
EXTRAS ?= test

.PHONY: test install probe stubs
test: install stubs
	cargo test --workspace --exclude aes-py
	$(PYTHON) -m pytest -q

# The checked-in python/aes/_core.pyi is the generated one (regenerate with
# `cargo run -p aes-py --bin stub_gen`), and it matches the installed module.
stubs: install
	cargo run -q -p aes-py --bin stub_gen -- --check
	$(PYTHON) -m mypy.stubtest aes._core --allowlist .mypy-stubtest-allowlist

install:
	$(PYTHON) -m pip install --quiet '.[$(EXTRAS)]'

# ECU-style no_std build probe (see probe/no-std/Cargo.toml).
probe:
	cd probe/no-std && cargo build --release
