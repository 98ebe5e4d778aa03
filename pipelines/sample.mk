# The bundled synthetic patient: heart-phantom writes its inputs (a beating two-chamber heart
# with an analytic volume curve) into patients/sample, then the pipeline runs on it, by all
# three routes to the volume curve, and compares each with the analytic truth.
SAMPLE ?= patients/sample
.PHONY: sample sample-inputs

sample-inputs: $(SAMPLE)/truth.csv

$(SAMPLE)/truth.csv:
	$(BIN)/heart-phantom --beating $(SAMPLE) --period 0.93 --frames 30

# A second make reads the generated inputs' file lists.
sample: sample-inputs
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) P=$(SAMPLE) sample-report

.PHONY: sample-report
SAMPLE_ROUTES := fields surfaces series
sample-report: $(OBSERVATIONS) $(foreach r,$(SAMPLE_ROUTES),$(P)/check/$(r)_vs_truth.csv)
	@echo "Observations of $(P) ($(OBSERVATIONS)):"
	@$(TRANSPOSE) $(OBSERVATIONS)
	@for r in $(SAMPLE_ROUTES); do echo "Volume curve by route '$$r', error against the analytic truth:"; \
	  $(TRANSPOSE) $(P)/check/$${r}_vs_truth.csv | grep -E 'rel_err|shift'; done

# Prints a one-row CSV as "column  value" lines.
TRANSPOSE := awk -F, 'NR==1{for(i=1;i<=NF;i++)h[i]=$$i} NR==2{for(i=1;i<=NF;i++)printf "  %-24s %s\n",h[i],$$i}'

$(P)/check:
	mkdir -p $@

$(P)/check/%_volumes.csv: | $(P)/check
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) P=$(P) VOLUME_INPUT=$* VOLUMES=$@ $@

$(P)/check/%_vs_truth.csv: $(P)/check/%_volumes.csv $(P)/truth.csv
	$(BIN)/heart-observe $< --period $(PERIOD) --reference $(P)/truth.csv -o $@
