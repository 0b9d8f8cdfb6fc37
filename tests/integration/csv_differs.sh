# Sourced by the integration tests.
# differs A.csv B.csv: prints "" when CSV B equals CSV A within 1e-9
# (relative above 1) in every cell, else the first difference.
differs() {
  awk -F, 'NR==FNR { a[FNR] = $0; n = FNR; next }
    { if (FNR > n) { print "extra row " FNR; exit }
      split(a[FNR], x, ",")
      if (FNR == 1) { if ($0 != a[1]) { print "headers differ"; exit } ; next }
      for (i = 1; i <= NF; i++) { d = $i - x[i]; if (d < 0) d = -d; s = (x[i] < 0 ? -x[i] : x[i]); if (d > 1e-9 * (s > 1 ? s : 1)) { print "row " FNR " col " i ": " $i " vs " x[i]; exit } }
      m = FNR }
    END { if (m + 0 != n + 0) print "rows: " m + 0 " vs " n }' "$1" "$2"
}
