# mk/50-python.mk — the pytest suite (tests/python/, every file there, whoever wrote it).
# The C-vs-reference and table-vs-scipy tests run the built programs, so `all` is made first.
# pytest's exit status 5 ("no tests collected") is a failure here, never a pass.
# OpenBLAS runs single-threaded: its threads spin on a busy machine and make the 4×4 Riccati
# solves 30× slower. PYTHONPATH puts this checkout's package first, whatever checkout the
# venv's editable install points at (a second clone sharing the venv re-points it).

.PHONY: test-python
test-python: $(DEPS_STAMP)
	@$(MAKE) --no-print-directory all
	@rc=0; OPENBLAS_NUM_THREADS=1 PYTHONPATH=$(CURDIR)/host_tools/python \
	    $(VENV)/bin/pytest -q tests/python || rc=$$?; \
	if [ $$rc -eq 5 ]; then echo "test-python: pytest collected no tests" >&2; fi; \
	exit $$rc

TESTS += test-python
HELP_LINES += test-python:pytest-suite-tests/python-reference-C-vs-reference-tables-paths-shm
