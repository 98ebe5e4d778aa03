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

# Verification of the dynamics: the Arostica et al. 2025 cardiac elastodynamics benchmark,
# monoventricle, steps 0A (active stress), 0B (cavity pressure), 1 (both).
#   make -f Makefile.pipeline verify-arostica [AROSTICA_GMSH=H | AROSTICA_RESOLUTION=N]
# -> verification/arostica_step_{0A,0B,1}.csv (time,p0_ux,p0_uy,p0_uz,p1_ux,p1_uy,p1_uz in s and
#    mm, every 10 ms, the benchmark's frame: long axis x, apex at -x), verification/arostica.csv
#    (per step and point: the distance to CardioMechanics' published curves, a code inside the
#    benchmark's cohort; pipelines/curve_error.awk), verification/arostica.png (the curves) and
#    each run's solver figures beside them. The mesh: Gmsh's of element size AROSTICA_GMSH = H
#    mm (default 5: 15,151 tetrahedra; 3.5: 40,524; 2.5: 103,984), made by
#    samples/verification/arostica_ellipsoid.geo as the benchmark's toolkit makes the mesh the
#    cohort ran on; or, given AROSTICA_RESOLUTION=N, heart-phantom's structured one (3312,
#    27072, 92016 tetrahedra at N = 1, 2, 3), whose flat facets stiffen the normal springs
#    against a twist (docs/arostica.md).
AROSTICA_RESOLUTION ?= 2
AROSTICA_GMSH ?= $(if $(filter command line environment,$(origin AROSTICA_RESOLUTION)),,5)
AROS := $(VERIFY)/arostica_$(if $(AROSTICA_GMSH),gmsh$(AROSTICA_GMSH),N$(AROSTICA_RESOLUTION))
AROSTICA_STEPS := 0A 0B 1
AROSTICA_REF := $(LAND_SAMPLES)/arostica_reference
.PHONY: verify-arostica

verify-arostica: $(AROS)/arostica.csv $(AROS)/arostica.png
	cp $(foreach s,$(AROSTICA_STEPS),$(AROS)/arostica_step_$(s).csv) $(AROS)/arostica.png $(VERIFY)/
	cp $< $(VERIFY)/arostica.csv
	@cat $(VERIFY)/arostica.csv

$(AROS):
	mkdir -p $@

ifeq ($(AROSTICA_GMSH),)
$(AROS)/lv.vtu $(AROS)/lv_surfaces.vtp &: | $(AROS)
	$(BIN)/heart-phantom --arostica-ellipsoid --resolution $(AROSTICA_RESOLUTION) \
	  -o $(AROS)/lv.vtu --surfaces $(AROS)/lv_surfaces.vtp
else
$(AROS)/lv.msh: $(LAND_SAMPLES)/arostica_ellipsoid.geo | $(AROS)
	gmsh -3 -setnumber h $(AROSTICA_GMSH) -format msh41 $< -o $@.tmp.msh > $(AROS)/gmsh.log
	mv $@.tmp.msh $@

$(AROS)/lv.vtu $(AROS)/lv_surfaces.vtp &: $(AROS)/lv.msh
	$(BIN)/heart-phantom --arostica-ellipsoid --gmsh $< \
	  -o $(AROS)/lv.vtu --surfaces $(AROS)/lv_surfaces.vtp
endif

$(AROS)/arostica_step_%.csv $(AROS)/step_%_solver.csv: $(LAND_SAMPLES)/arostica_step_%.yaml $(AROS)/lv.vtu $(AROS)/lv_surfaces.vtp
	$(LAUNCHER) $(BIN)/heart-simulate --dynamic $< --mesh $(AROS)/lv.vtu \
	  --surfaces $(AROS)/lv_surfaces.vtp -o $(AROS)/arostica_step_$*.csv \
	  --summary $(AROS)/step_$*_solver.csv

$(AROS)/arostica.csv: $(foreach s,$(AROSTICA_STEPS),$(AROS)/arostica_step_$(s).csv)
	{ echo step,probe,red,relative_l2,max_difference_mm,peak_mm,reference_peak_mm,wall_s,cells; \
	  for s in $(AROSTICA_STEPS); do \
	    w=$$(awk -F, '$$1=="total_s"{printf "%.1f", $$2}' $(AROS)/step_$${s}_solver.csv); \
	    c=$$(awk -F, '$$1=="tetrahedra"{print $$2}' $(AROS)/step_$${s}_solver.csv); \
	    awk -F, -v scale_ref=1000 -f $(HEARTCAL)/pipelines/curve_error.awk \
	      $(AROS)/arostica_step_$$s.csv $(AROSTICA_REF)/cardiomechanics_step_$$s.csv \
	      | awk -v s=$$s -v w=$$w -v c=$$c 'NR>1{print s "," $$0 "," w "," c}' || exit 2; \
	  done; } > $@.tmp && mv $@.tmp $@

$(AROS)/arostica.png: $(foreach s,$(AROSTICA_STEPS),$(AROS)/arostica_step_$(s).csv)
	gnuplot -e "dir='$(AROS)'; ref='$(AROSTICA_REF)'; out='$@.tmp'" \
	  $(HEARTCAL)/pipelines/arostica.gp && mv $@.tmp $@
