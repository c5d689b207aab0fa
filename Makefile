# The README's commands. Each first makes sure .venv matches environment.txt.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed
# Numbered notebooks in order; the overview (00_) reads the others' results, so it runs last.
OVERVIEW  := $(wildcard notebooks/00_*.ipynb)
NOTEBOOKS := $(filter-out $(OVERVIEW),$(sort $(wildcard notebooks/[0-9]*.ipynb))) $(OVERVIEW)
# Reading order (make html): the overview first.
READING   := $(OVERVIEW) $(filter-out $(OVERVIEW),$(NOTEBOOKS))
# Notebooks run JOBS at a time (make reproduce, and strict nbval in make test); the longest ones (09 and 10,
# their calibrations) start first, so that the workers finish together.
JOBS    ?= 2
LONGEST := $(wildcard notebooks/09_*.ipynb notebooks/10_*.ipynb)
# The numerical settings of make test-machines: each changes the last bits as another machine would
# (one OpenBLAS thread; glibc's libm without FMA; the data moved by up to 4 ulps, FLEXPANEL_ULPS).
MACHINES := OPENBLAS_NUM_THREADS=1 GLIBC_TUNABLES=glibc.cpu.hwcaps=-FMA FLEXPANEL_ULPS=4

.PHONY: reproduce notebook test test-machines lab html bench bench-record venv times

venv: $(STAMP)

# (Re)create the environment when it is missing or older than its pins.
$(STAMP): environment.txt pyproject.toml
	@$(PYTHON) -c 'import sys; sys.exit(0 if sys.version_info >= (3, 11, 5) else f"Python 3.11.5 or newer is needed (the pins of environment.txt: soupsieve 4.1.4), not {sys.version.split()[0]}")'
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet -r environment.txt
	@# Build matplotlib's font cache now, so that no notebook prints the notice.
	$(BIN)/python -c 'import matplotlib.pyplot'
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/python tools/run_notebooks.py --jobs $(JOBS) $(addprefix --first ,$(LONGEST)) \
	    $(addprefix --last ,$(OVERVIEW)) $(NOTEBOOKS)

# One notebook, e.g. make notebook NB=03 (or NB=05b): re-executes it and rewrites only its outputs and the
# files of figures/ it writes (README, "The notebooks"). The overview reads every result table: after a
# change, make notebook NB=00 refreshes it.
NB ?=
notebook: $(STAMP)
	@test -n "$(NB)" || { echo "make notebook NB=<number>, e.g. make notebook NB=03 (notebooks: $(notdir $(NOTEBOOKS)))"; exit 2; }
	@test -n "$(wildcard notebooks/$(NB)_*.ipynb)" || { echo "no notebook notebooks/$(NB)_*.ipynb"; exit 2; }
	$(BIN)/python tools/run_notebooks.py $(wildcard notebooks/$(NB)_*.ipynb)

# Unit tests and doctests (src/ and this README) on JOBS workers, a file per worker; then strict
# nbval of every notebook, run in a temporary folder (the overview, which reads the others' result
# tables, alone at the end), and every figure file they wrote compared with figures/, byte for byte
# (tools/test_notebooks.py). Nothing in the work tree is written. Every step runs; any failure fails.
test: $(STAMP)
	@status=0; \
	$(BIN)/python -m pytest -p no:cacheprovider -n $(JOBS) --dist loadfile tests \
	    --doctest-modules src/flexpanel --doctest-glob=README.md README.md || status=1; \
	$(BIN)/python tools/test_notebooks.py --jobs $(JOBS) $(addprefix --last ,$(OVERVIEW)) $(NOTEBOOKS) || status=1; \
	exit $$status

# The notebooks' test as other machines would run it: strict nbval and the figure comparison again,
# once under each setting of MACHINES, all against the same stored outputs (.ci/run runs it).
test-machines: $(STAMP)
	@status=0; \
	for setting in $(MACHINES); do \
	    $(BIN)/python tools/test_notebooks.py --env $$setting --jobs $(JOBS) $(addprefix --last ,$(OVERVIEW)) \
	        $(NOTEBOOKS) || status=1; \
	done; \
	exit $$status

# JupyterLab on notebooks/; as root it needs --allow-root. Options pass through LAB_ARGS, e.g.
#   make lab LAB_ARGS="--no-browser --ip=0.0.0.0 --port=8890"
# (tools/check_lab.py starts it this way on a free port and checks that /lab answers).
LAB_ARGS ?=
lab: $(STAMP)
	$(BIN)/jupyter lab $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_ARGS) notebooks

# Every benchmarks/bench_*.py in order (timings, not tests: medians on this machine).
BENCHMARKS := $(sort $(wildcard benchmarks/bench_*.py))
bench: $(STAMP)
	@for script in $(BENCHMARKS); do echo "== $$script"; $(BIN)/python $$script || exit 1; done

# Record new medians in benchmarks/results_forward.csv and results_ik.csv (shown by notebooks 07
# and 00), rewrite the README's speed tables from them, then re-execute the notebooks so that
# their stored outputs show them; commit all of it.
bench-record: $(STAMP)
	$(BIN)/python benchmarks/bench_forward.py --record
	$(BIN)/python benchmarks/bench_ik.py --record
	$(BIN)/python benchmarks/readme_speed.py
	$(MAKE) reproduce

# Static pages of the executed notebooks in reading order (stored outputs, figures embedded; no
# kernel runs): navigation, html/index.html, alt text, links to figures/ (copied), the animation;
# no script or stylesheet from outside, so they read offline.
HTML_DIR ?= html
html: $(STAMP)
	$(BIN)/python tools/build_html.py --output-dir $(HTML_DIR) $(READING)

# The README's command times, measured on a fresh clone of HEAD (about 10 min: the first make test
# with the .venv build, then make test, make reproduce and make html three times each), recorded in
# benchmarks/results_commands.csv, and written into README.md between <!-- times:start/end -->.
times:
	$(PYTHON) tools/measure_times.py --readme README.md
