# Stage 5: the forward beat.
#   $(P)/ep/activated.vtu, $(P)/mesh/surfaces.vtp (+ $(P)/params.yaml, optional: every
#   parameter not in it takes its default; heart-simulate --print-defaults lists them)
#   -> $(P)/sim/curves.csv (volumes, pressures, flows, phases per step), $(P)/sim/beat.csv
#      (EDV, ESV, EF, peak pressures, stroke work, power; solver figures)
# Settings: BEATS (number of beats), SIMULATE_ARGS (more heart-simulate options, e.g.
# --series $(P)/sim/series.pvd --every 4).
BEATS ?= 1
SIMULATE_ARGS ?=
PARAMS := $(wildcard $(P)/params.yaml)
.PHONY: beat

beat: $(P)/sim/curves.csv

$(P)/sim:
	mkdir -p $@

$(P)/sim/curves.csv $(P)/sim/beat.csv &: $(P)/ep/activated.vtu $(ED_SURFACES) $(PARAMS) | $(P)/sim
	$(LAUNCHER) $(BIN)/heart-simulate --mesh $< --surfaces $(ED_SURFACES) \
	  $(if $(PARAMS),--params $(PARAMS)) --beats $(BEATS) $(SIMULATE_ARGS) \
	  -o $(P)/sim/curves.csv --summary $(P)/sim/beat.csv
