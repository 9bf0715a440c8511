# Tables for bench/run.sh's refinement section, from results.raw lines
# "tag=ROW:PEER mode=cold|pair [proc=N] key=value ...": cold keeps the
# fastest run per row and peer (and the largest peak), pair the median over
# the processes of each process's own ratios.
{
    delete f
    for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
    split(f["tag"], tp, ":")
    row = tp[1]; peer = tp[2]
    if (!(row in seen)) { seen[row] = 1; order[++nrows] = row }
    if (f["mode"] == "cold") {
        t = f["first_total_ms"] + 0
        if (!((row, peer) in ct) || t < ct[row, peer]) ct[row, peer] = t
        if (f["peak_kb"] + 0 > cp[row, peer]) cp[row, peer] = f["peak_kb"] + 0
        if (f["status"] != "" && f["status"] != 0) failed[row, peer] = 1
        if (peer == "osd") { faces[row] = f["faces_out"]; osum[row] = f["checksum"] + 0; osq[row] = f["sumsq"] + 0 }
        if (peer == "ours") { ssum[row] = f["checksum"] + 0; ssq[row] = f["sumsq"] + 0 }
    } else if (f["mode"] == "pair") {
        p = f["proc"]
        if (!((row, p) in pseen)) { pseen[row, p] = 1; pproc[row, ++pn[row]] = p }
        pt[row, p, peer] = f["min_total_ms"] + 0
        if (f["warm_faults"] + 0 > 0) nfaulty++
        npair++
    }
}
function div(a, b) { return b > 0 ? a / b : 0 }
function median(x, n,   i, j, t) {
    for (i = 2; i <= n; i++) for (j = i; j > 1 && x[j - 1] > x[j]; j--) { t = x[j]; x[j] = x[j - 1]; x[j - 1] = t }
    return n % 2 ? x[(n + 1) / 2] : (x[n / 2] + x[n / 2 + 1]) / 2
}
function mark(x, target) { return x <= target * 1.05 ? sprintf("%.2f", x) : sprintf("%.2f (over)", x) }
function agree(row,   d, d2) {
    if (!(row in osum)) return "-"
    d = div(osq[row] > ssq[row] ? osq[row] - ssq[row] : ssq[row] - osq[row], osq[row])
    d2 = (osum[row] > ssum[row] ? osum[row] - ssum[row] : ssum[row] - osum[row]) / (osq[row] > 0 ? sqrt(osq[row]) : 1)
    return d < 1e-9 && d2 < 1e-9 ? "yes" : "NO"
}
END {
    printf "\n### Refinement, interpolation and limit against OpenSubdiv\n\n#### Cold: a fresh process per run, one thread (fastest run, ms; peak MB)\n\n"
    printf "| row | OSD | ours | **ours/OSD** (<= 0.5) | OSD peak | ours peak | **peak ratio** (<= 0.5) | `subdivide` process | **process/OSD** (<= 1.0) |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]; o = ct[row, "osd"]; s = ct[row, "ours"]; w = ct[row, "sub"]
        op = cp[row, "osd"] / 1024; sp = cp[row, "ours"] / 1024
        printf "| %s | %.1f | %.1f | **%s** | %.0f | %.0f | **%s** | %s | **%s** |\n", row, o, s,
            mark(div(s, o), 0.5), op, sp, mark(div(sp, op), 0.5), ((row, "sub") in failed) ? "FAILED" : sprintf("%.0f", w),
            mark(div(w, o), 1.0)
        if (agree(row) == "yes") nagree++
    }
    printf "\n(limit positions agree with OpenSubdiv's on %d of %d rows)\n", nagree, nrows
    if (npair) {
        printf "\n#### Warm: both peers in turn in one process (ms: minimum per peer; ratios: median over %d processes per row)\n\n", pn[order[1]]
        printf "| row | OSD | ours | ours, 2 threads | **ours/OSD** (<= 0.5) | 2-thread speed-up |\n"
        printf "|---|---:|---:|---:|---:|---:|\n"
        for (r = 1; r <= nrows; r++) {
            row = order[r]; n = pn[row] + 0
            if (!n) continue
            bo = 1e300
            for (k = 1; k <= n; k++) {
                p = pproc[row, k]
                o = pt[row, p, "osd1"]; s1 = pt[row, p, "ours1"]; s2 = pt[row, p, "ours2"]
                rs[k] = div(s1, o); ss[k] = div(s1, s2)
                if (o < bo) { bo = o; b1 = s1; b2 = s2 }
            }
            printf "| %s | %.1f | %.1f | %.1f | **%s** | %.2f |\n", row, bo, b1, b2, mark(median(rs, n), 0.5), median(ss, n)
        }
        printf "\n(%d of %d warm lines had page faults after the first round)\n", nfaulty, npair
    }
    printf "\n(refinement section: %s)\n", elapsed
}
