# The bundled synthetic patients, made by heart-phantom:
#   patients/phantom  the biventricular labelled image, meshed by heart-mesh (PHANTOM_CELLS
#                     tetrahedra, 20,000 by default so that its beat takes a few minutes on a
#                     laptop), with fibres, activation times and one beat of heart-simulate;
#   patients/sample   a beating two-chamber heart with an analytic volume curve: the volume
#                     stage runs on it by all three routes and is compared with the truth.
SAMPLE ?= patients/sample
PHANTOM ?= patients/phantom
PHANTOM_CELLS ?= 20000
.PHONY: sample sample-inputs sample-mesh sample-beat

sample-inputs: $(SAMPLE)/truth.csv

$(PHANTOM)/labels.mha:
	$(BIN)/heart-phantom -o $@ --volumes $(PHANTOM)/exact_volumes.csv

sample-mesh: $(PHANTOM)/labels.mha
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) P=$(PHANTOM) MESH_CELLS=$(PHANTOM_CELLS) mesh activation
	@echo "Mesh of $(PHANTOM) ($(PHANTOM)/mesh/quality.csv); exact cavities: $$(tail -1 $(PHANTOM)/exact_volumes.csv) mL (LV,RV,myocardium)"
	@awk -F, 'NR>1{printf "  %-26s %s\n",$$1,$$2}' $(PHANTOM)/mesh/quality.csv
	@echo "Activation of $(PHANTOM) from both endocardia at t = 0 ($(PHANTOM)/ep/activation.csv):"
	@awk -F, 'NR>1{printf "  %-26s %s\n",$$1,$$2}' $(PHANTOM)/ep/activation.csv

$(SAMPLE)/truth.csv:
	$(BIN)/heart-phantom --beating $(SAMPLE) --period 0.93 --frames 30

sample-beat: sample-mesh
	$(MAKE) -f $(firstword $(MAKEFILE_LIST)) P=$(PHANTOM) MESH_CELLS=$(PHANTOM_CELLS) beat
	@echo "One beat of $(PHANTOM) ($(PHANTOM)/sim/curves.csv, $(PHANTOM)/sim/beat.csv):"
	@awk -F, 'NR>1{printf "  %-26s %s\n",$$1,$$2}' $(PHANTOM)/sim/beat.csv

# A second make reads the generated inputs' file lists.
sample: sample-inputs sample-beat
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
