# Tables for bench/run.sh's shading section: reads results_shade.raw lines
# ("tag=ROW:MODE+THREADS mode=cold|warm key=value ..."), keeps per (tag,
# mode) the record of the fastest process, prints markdown.  A warm
# process runs base, shade and shade-all in turn and prints them in that
# order: its ratios compare like with like, so the warm ratios are the
# median over the processes of each process's own ratio.
{
    delete f
    for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
    # keep, per (tag, mode), the whole record of the fastest process
    key = f["tag"] SUBSEP f["mode"]
    tot = (f["mode"] == "warm") ? f["min_total_ms"] + 0 : f["first_total_ms"] + 0
    if (!(key in best) || tot < best[key]) {
        best[key] = tot
        for (k in f) v[key, k] = f[k]
    }
    if (f["mode"] == "warm") { nwarm++; if (f["warm_faults"] + 0 > 0) { nfaulty++; if (f["warm_faults"] + 0 > maxf) maxf = f["warm_faults"] + 0 } }
    split(f["tag"], tp, ":")
    if (f["mode"] == "warm") {
        wt = tp[2]; sub(/[0-9]+$/, "", wt); th = substr(tp[2], length(wt) + 1)
        if (wt == "base") { lastbase[tp[1], th] = f["min_total_ms"] + 0; np[tp[1], th]++ }
        else if (lastbase[tp[1], th] > 0) { rk = tp[1] SUBSEP tp[2]; ratios[rk, ++nr[rk]] = f["min_total_ms"] / lastbase[tp[1], th] }
        pt[tp[1], th, np[tp[1], th], wt] = f["min_total_ms"] + 0
    }
    if (!(tp[1] in seen)) { seen[tp[1]] = 1; order[++nrows] = tp[1] }
}
function g(row, what, mode, k) { return v[row ":" what, mode, k] + 0 }
function div(a, b) { return b > 0 ? a / b : 0 }
# median over the warm processes of what/base in each
function med(row, what,   rk, n, i, j, x, a) {
    rk = row SUBSEP what; n = nr[rk]
    if (n == 0) return 0
    for (i = 1; i <= n; i++) a[i] = ratios[rk, i]
    for (i = 2; i <= n; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
function ratio(row, what, mode, a, b) { return mode == "warm" ? med(row, what) : div(a, b) }
# median over the warm processes of what's 1-thread / 2-thread time in each
function spm(row, what,   n, i, j, x, a) {
    n = np[row, "1"] < np[row, "2"] ? np[row, "1"] : np[row, "2"]
    if (n == 0) return 0
    for (i = 1; i <= n; i++) a[i] = div(pt[row, "1", i, what], pt[row, "2", i, what])
    for (i = 2; i <= n; i++) { x = a[i]; for (j = i - 1; j >= 1 && a[j] > x; j--) a[j + 1] = a[j]; a[j + 1] = x }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
function speedup(row, what, mode, a, b) { return mode == "warm" ? spm(row, what) : div(a, b) }
# warm times: all three modes from the process whose base was fastest
function t(row, what, mode,   wt, th, k, bk) {
    if (mode == "cold") return g(row, what, mode, "first_total_ms")
    wt = what; sub(/[0-9]+$/, "", wt); th = substr(what, length(wt) + 1)
    bk = 0
    for (k = 1; k <= np[row, th]; k++) if (bk == 0 || pt[row, th, k, "base"] < pt[row, th, bk, "base"]) bk = k
    return bk ? pt[row, th, bk, wt] : 0
}
function table(mode, title,   r, row, b1, s1, b2, s2) {
    printf "\n#### %s\n\n", title
    printf "| input, L = 3 | base | shade | **shade/base** (<= 1.5) | base, 2 thr. | shade, 2 thr. | shade/base, 2 thr. | base speed-up | shade speed-up |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        b1 = t(row, "base1", mode); s1 = t(row, "shade1", mode); b2 = t(row, "base2", mode); s2 = t(row, "shade2", mode)
        if (b1 == 0) continue  # not measured in this mode
        printf "| %s | %.1f | %.1f | **%.2f** | %.1f | %.1f | %.2f | %.2f | %.2f |\n", row, b1, s1, ratio(row, "shade1", mode, s1, b1),
            b2, s2, ratio(row, "shade2", mode, s2, b2), speedup(row, "base", mode, b1, b2), speedup(row, "shade", mode, s1, s2)
    }
}
END {
    printf "\n### Shading: `ss_shade` (A4) against refinement + limit + n_L (\"base\"), level 3 (ms; target shade/base <= 1.5)\n"
    table("cold", "Cold: a fresh process per run (fastest run)")
    table("warm", "Warm: the modes in turn in one process (times: the process with the fastest base; ratios: median over the processes)")
    printf "\n(page faults after the first round: %d of %d warm (process, mode) pairs had any, at most %d)\n", nfaulty, nwarm, maxf
    printf "\n#### Peak memory (cold process, MB)\n\n| input, L = 3 | base | shade | **shade/base** |\n|---|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        pb = g(row, "base1", "cold", "peak_kb"); ps = g(row, "shade1", "cold", "peak_kb")
        printf "| %s | %.1f | %.1f | **%.2f** |\n", row, pb / 1024, ps / 1024, div(ps, pb)
    }
    printf "\n(shading section: %s)\n", elapsed
}
