# First use creates .venv, installs the CPU build of torch 2.13.0, then zenbots with its dev extras.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: demo test test-fast docs lint bench clean

$(STAMP): pyproject.toml
	test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --upgrade pip
	$(BIN)/python -m pip install torch==2.13.0
	$(BIN)/python -m pip install -e '.[dev]'
	touch $(STAMP)

DEMO := runs/demo

# A short two-process training of nav_random_empty with Table 2's tuned recipe (8,000 steps,
# about 80 s here; 100 % success on 20 fresh episodes for seeds 0, 1 and 2, docs/results/demo.md),
# then its evaluation, plot and GIF.
demo: $(STAMP)
	rm -rf $(DEMO)
	$(BIN)/zenbots train --world nav_random_empty --recipe tuned --steps 8000 --seed 1 \
		--out $(DEMO) --eval-every 4000 --eval-episodes 5
	$(BIN)/zenbots eval --run $(DEMO) --episodes 20
	$(BIN)/zenbots plot --run $(DEMO) --out $(DEMO)/curves.png
	$(BIN)/zenbots render --run $(DEMO) --out $(DEMO)/episode.gif
	@echo "demo done: learning curves in $(DEMO)/curves.png, an episode in $(DEMO)/episode.gif,"
	@echo "metrics in $(DEMO)/metrics.jsonl and $(DEMO)/tensorboard; continue it with"
	@echo "  $(BIN)/zenbots train --resume $(DEMO) --steps 100000"

test: $(STAMP)
	$(BIN)/ruff check .
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs build --strict --quiet
	$(BIN)/python -m pytest

test-fast: $(STAMP)  # the inner loop: no slow or install tests
	$(BIN)/python -m pytest -m "not slow" -x -q

docs: $(STAMP)
	NO_MKDOCS_2_WARNING=1 $(BIN)/mkdocs serve

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .

bench: $(STAMP)
	$(BIN)/zenbots bench

clean:
	rm -rf $(VENV) build *.egg-info
