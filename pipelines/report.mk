# Stage 8: the patient's report (heart-report).
#   the calibration ($(CAL)/verify, utK/, params.yaml, errors.csv), the observed curve, the
#   model's summaries (mesh/quality.csv, ep/activation.csv, ep/unload.csv), the labels and
#   any sweep's figures
#   -> $(P)/report/report.md (figures/*.png beside it) and report.html (self-contained)
# Made again when any of those files changes.
REPORT := $(P)/report
.PHONY: report

report: $(REPORT)/report.html

$(REPORT)/report.md $(REPORT)/report.html &: $(CAL)/errors.csv $(CAL)/params.yaml $(OBSERVED) \
    $(P)/mesh/quality.csv $(P)/ep/activation.csv $(wildcard $(LABEL_IMAGE) $(P)/ep/unload.csv \
    $(P)/sensitivity/*/analysis/done)
	$(BIN)/heart-report $(P) --observed $(OBSERVED) --observe $(OBSERVE) \
	  $(if $(wildcard $(LABEL_IMAGE)),--labels $(LABEL_IMAGE)) -o $(REPORT)
	@echo "report: $(REPORT)/report.html"
	@awk -F, 'NR == 1 || $$1 ~ /^(LV|RV)_/ {printf "  %-16s %12s %12s %10s\n", $$1, $$2, $$3, $$4}' $(CAL)/errors.csv
