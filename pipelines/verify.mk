# Verification: the Land et al. 2015 cardiac mechanics benchmark (../shared/reference).
#   make -f Makefile.pipeline verify-land2015 [LAND_RESOLUTION=N] [LAND_ELEMENT=quadratic]
# -> verification/land2015.csv (quantity,value_mm,cells), with the load paths and solver
#    figures of each problem beside it. N: ellipsoid layers through the wall (problems 2, 3;
#    60 N^2 (20 N - 1) tetrahedra); the beam (problem 1) at spacing 0.5/N mm. LAND_ELEMENT:
#    linear (the nodal-pressure tetrahedron, land2015_pK.yaml) or quadratic (10-node cells
#    with a mean dilatation, land2015_pK_quadratic.yaml).
LAND_RESOLUTION ?= 2
LAND_ELEMENT ?= linear
VERIFY ?= verification
LAND_SUFFIX := $(if $(filter quadratic,$(LAND_ELEMENT)),_quadratic)
LAND := $(VERIFY)/land2015_N$(LAND_RESOLUTION)$(LAND_SUFFIX)
LAND_SAMPLES := $(HEARTCAL)/samples/verification
BEAM_SPACING := $(shell awk 'BEGIN{printf "%.10g", 0.5 / $(LAND_RESOLUTION)}')
.PHONY: verify-land2015

# The table of the resolution asked for, copied to verification/land2015.csv.
verify-land2015: $(LAND)/land2015.csv
	cp $< $(VERIFY)/land2015.csv
	@cat $(VERIFY)/land2015.csv

$(LAND):
	mkdir -p $@

$(LAND)/beam.vtu $(LAND)/beam_surfaces.vtp &: | $(LAND)
	$(BIN)/heart-phantom --land-beam $(BEAM_SPACING) -o $(LAND)/beam.vtu --surfaces $(LAND)/beam_surfaces.vtp

$(LAND)/ellipsoid.vtu $(LAND)/ellipsoid_surfaces.vtp &: | $(LAND)
	$(BIN)/heart-phantom --land-ellipsoid --resolution $(LAND_RESOLUTION) -o $(LAND)/ellipsoid.vtu \
	  --surfaces $(LAND)/ellipsoid_surfaces.vtp

$(LAND)/p1.csv $(LAND)/p1_solver.csv &: $(LAND_SAMPLES)/land2015_p1$(LAND_SUFFIX).yaml $(LAND)/beam.vtu $(LAND)/beam_surfaces.vtp
	$(LAUNCHER) $(BIN)/heart-simulate --static $< --mesh $(LAND)/beam.vtu \
	  --surfaces $(LAND)/beam_surfaces.vtp -o $(LAND)/p1.csv --summary $(LAND)/p1_solver.csv

$(LAND)/p%.csv $(LAND)/p%_solver.csv &: $(LAND_SAMPLES)/land2015_p%$(LAND_SUFFIX).yaml $(LAND)/ellipsoid.vtu $(LAND)/ellipsoid_surfaces.vtp
	$(LAUNCHER) $(BIN)/heart-simulate --static $< --mesh $(LAND)/ellipsoid.vtu \
	  --surfaces $(LAND)/ellipsoid_surfaces.vtp -o $(LAND)/p$*.csv --summary $(LAND)/p$*_solver.csv

# The last row of each load path; the column of a probe found by name.
LAST = awk -F, -v col=$(2) -v name=$(3) -v cells=$$(awk -F, '$$1=="tetrahedra"{print $$2}' $(4)) \
  'NR==1{for(i=1;i<=NF;i++)if($$i==col)c=i} END{printf "%s,%s,%s\n",name,v,cells} {v=$$c}' $(1)

$(LAND)/land2015.csv: $(LAND)/p1.csv $(LAND)/p2.csv $(LAND)/p3.csv
	{ echo quantity,value_mm,cells; \
	  $(call LAST,$(LAND)/p1.csv,tip_z_mm,p1_deflection,$(LAND)/p1_solver.csv); \
	  $(call LAST,$(LAND)/p2.csv,endo_apex_z_mm,p2_endo_apex_z,$(LAND)/p2_solver.csv); \
	  $(call LAST,$(LAND)/p2.csv,epi_apex_z_mm,p2_epi_apex_z,$(LAND)/p2_solver.csv); \
	  $(call LAST,$(LAND)/p3.csv,endo_apex_z_mm,p3_endo_apex_z,$(LAND)/p3_solver.csv); \
	  $(call LAST,$(LAND)/p3.csv,epi_apex_z_mm,p3_epi_apex_z,$(LAND)/p3_solver.csv); } > $@.tmp && mv $@.tmp $@
