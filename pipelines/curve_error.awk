# Distance between two probe curves (time,P_ux,P_uy,P_uz,... per probe P), sample by sample:
#   awk -F, -v scale_ref=1000 -f curve_error.awk ours.csv reference.csv
# scale_ref multiplies the reference's displacements (1000: metres to the mm of ours). The two
# files must have the same times. Per probe: RED, the mean over the samples of |u - r| / |r|
# (the benchmark's eq. 21 against one reference), counting the samples where |r| is at least
# 1e-3 of its largest value (at rest the ratio measures round-off); the relative L2 distance
# sqrt(sum |u - r|^2 / sum |r|^2); the largest |u - r| (mm); and the peak |u| and |r| (mm).
BEGIN { OFS = "," }
FNR == 1 { file++; if (file == 1) for (i = 2; i <= NF; i++) name[i] = $i; ncol = NF; next }
file == 1 { n1++; t1[n1] = $1; for (i = 2; i <= NF; i++) u[n1, i] = $i; next }
file == 2 {
  n2++
  if (n2 > n1 || ($1 - t1[n2]) * ($1 - t1[n2]) > 1e-12) { print "curve_error: times differ at row " n2 > "/dev/stderr"; bad = 1; exit 2 }
  for (i = 2; i <= NF; i++) r[n2, i] = scale_ref * $i
}
END {
  if (bad) exit 2
  if (n1 != n2) { print "curve_error: " n1 " rows against " n2 > "/dev/stderr"; exit 2 }
  print "probe,red,relative_l2,max_difference_mm,peak_mm,reference_peak_mm"
  for (p = 2; p + 2 <= ncol; p += 3) {
    rmax = 0
    for (k = 1; k <= n1; k++) {
      rn = sqrt(r[k, p]^2 + r[k, p + 1]^2 + r[k, p + 2]^2); rnorm[k] = rn
      if (rn > rmax) rmax = rn
    }
    red = 0; m = 0; d2 = 0; r2 = 0; dmax = 0; umax = 0
    for (k = 1; k <= n1; k++) {
      d = sqrt((u[k, p] - r[k, p])^2 + (u[k, p + 1] - r[k, p + 1])^2 + (u[k, p + 2] - r[k, p + 2])^2)
      un = sqrt(u[k, p]^2 + u[k, p + 1]^2 + u[k, p + 2]^2)
      if (rnorm[k] >= 1e-3 * rmax && rmax > 0) { red += d / rnorm[k]; m++ }
      d2 += d * d; r2 += rnorm[k]^2
      if (d > dmax) dmax = d
      if (un > umax) umax = un
    }
    probe = name[p]; sub(/_ux$/, "", probe)
    printf "%s,%.4f,%.4f,%.4g,%.4g,%.4g\n", probe, (m ? red / m : 0), (r2 > 0 ? sqrt(d2 / r2) : 0), dmax, umax, rmax
  }
}
