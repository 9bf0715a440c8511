# Tables for bench/run.sh's refinement section: reads results.raw lines
# ("tag=ROW:PEER mode=cold|warm|thp key=value ..."), keeps per (tag, mode)
# the record of the fastest process, prints markdown.
{
    delete f
    for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
    if (f["mode"] == "pair") {
        # paired processes (pair_refine): per row and process, each peer's total
        split(f["tag"], tp, ":")
        pt[tp[1], f["proc"], tp[2]] = f["min_total_ms"] + 0
        if (tp[2] ~ /^pours1cpu/) { # one thread pinned to a processor: the fastest and slowest per process
            k = tp[1] SUBSEP f["proc"]
            if (!(k in pfast) || f["min_total_ms"] + 0 < pfast[k]) pfast[k] = f["min_total_ms"] + 0
            if (!(k in pslow) || f["min_total_ms"] + 0 > pslow[k]) pslow[k] = f["min_total_ms"] + 0
        }
        if (!((tp[1], f["proc"]) in pseen)) { pseen[tp[1], f["proc"]] = 1; pn[tp[1]]++; pproc[tp[1], pn[tp[1]]] = f["proc"] }
        npair++
        if (f["warm_faults"] + 0 > 0) { npfaulty++; if (f["warm_faults"] + 0 > pmaxf) pmaxf = f["warm_faults"] + 0 }
        next
    }
    # keep, per (tag, mode), the whole record of the fastest process
    key = f["tag"] SUBSEP f["mode"]
    tot = (f["mode"] == "warm") ? f["min_total_ms"] + 0 : f["first_total_ms"] + 0
    if (!(key in best) || tot < best[key]) {
        best[key] = tot
        for (k in f) v[key, k] = f[k]
    }
    modes[f["mode"]] = 1
    if (f["mode"] == "warm") { nwarm++; if (f["warm_faults"] + 0 > 0) { nfaulty++; if (f["warm_faults"] + 0 > maxf) maxf = f["warm_faults"] + 0 } }
    split(f["tag"], tp, ":")
    if (!(tp[1] in seen)) { seen[tp[1]] = 1; order[++nrows] = tp[1] }
}
function div(a, b) { return b > 0 ? a / b : 0 }
# median of x[1..n] (sorted in place)
function median(x, n,   i, j, t) {
    for (i = 2; i <= n; i++) for (j = i; j > 1 && x[j - 1] > x[j]; j--) { t = x[j]; x[j] = x[j - 1]; x[j - 1] = t }
    return n % 2 ? x[(n + 1) / 2] : (x[n / 2] + x[n / 2 + 1]) / 2
}
function pairtable(   r, row, n, k, p, rs, ss, sf, cap, bt, list, o, s1, s2, bo, pinned) {
    printf "\n#### Warm, paired: both peers in turn in one process (ratios within each process, median of the processes)\n\n"
    printf "| row | processes | OSD total | ours total | ours 2 threads | **ours/OSD** (median) | ours/OSD per process | 2-thread speed-up over the unpinned run (median) | ours 1 thread pinned: fastest / slowest processor | **2-thread speed-up over the fastest processor** (median) | two-processor bound 1 + fastest/slowest (median) |\n"
    printf "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        n = pn[row] + 0
        if (!n) continue
        list = ""; bo = 1e300; pinned = 1
        for (k = 1; k <= n; k++) {
            p = pproc[row, k]
            o = pt[row, p, "posd"]; s1 = pt[row, p, "pours1"]; s2 = pt[row, p, "pours2"]
            rs[k] = div(s1, o); ss[k] = div(s1, s2)
            if ((row, p) in pfast) { sf[k] = div(pfast[row, p], s2); cap[k] = 1 + div(pfast[row, p], pslow[row, p]) }
            else pinned = 0
            list = list (k > 1 ? ", " : "") sprintf("%.2f", rs[k])
            if (o < bo) { bo = o; bt[1] = o; bt[2] = s1; bt[3] = s2; bt[4] = pfast[row, p]; bt[5] = pslow[row, p] }
        }
        if (pinned)
            printf "| %s | %d | %.1f | %.1f | %.1f | **%.2f** | %s | %.2f | %.1f / %.1f | **%.2f** | %.2f |\n", row, n, bt[1], bt[2],
                bt[3], median(rs, n), list, median(ss, n), bt[4], bt[5], median(sf, n), median(cap, n)
        else
            printf "| %s | %d | %.1f | %.1f | %.1f | **%.2f** | %s | %.2f | - | - | - |\n", row, n, bt[1], bt[2], bt[3],
                median(rs, n), list, median(ss, n)
    }
    printf "\n(times: the process with the fastest OpenSubdiv run; page faults after the first round: %d of %d paired lines had any, at most %d)\n", npfaulty, npair, pmaxf
}
function g(row, peer, mode, k) { return v[row ":" peer, mode, k] + 0 }
function ph(row, peer, mode, p,   pre) {
    pre = (mode == "warm") ? "min_" : "first_"
    if (p == "topo" && peer == "osd") return g(row, peer, mode, pre "create_ms") + g(row, peer, mode, pre "refine_ms")
    if (p == "topo") return g(row, peer, mode, pre "refine_ms")
    return g(row, peer, mode, pre p "_ms")
}
function timetable(mode, title,   r, row, o, s, tb) {
    printf "\n#### %s\n\n", title
    printf "| row | faces out | OSD topo | OSD interp | OSD limit | **OSD total** | ours topo | ours interp | ours limit | **ours total** | **ours/OSD** | ours, full last level: total (topo+interp+limit) | ours/OSD, full last level | full level, limit via tables (build+eval) |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        o = ph(row, "osd", mode, "total"); s = ph(row, "ours1", mode, "total")
        tb = ph(row, "ours1t", mode, "limit"); fl = ph(row, "ours1f", mode, "total")
        printf "| %s | %d | %.1f | %.1f | %.1f | **%.1f** | %.1f | %.1f | %.1f | **%.1f** | **%.2f** | %s | %s | %s |\n", row,
            g(row, "osd", "cold", "faces_out"),
            ph(row, "osd", mode, "topo"), ph(row, "osd", mode, "interp"), ph(row, "osd", mode, "limit"), o,
            ph(row, "ours1", mode, "topo"), ph(row, "ours1", mode, "interp"), ph(row, "ours1", mode, "limit"),
            s, (o > 0 ? s / o : 0),
            (fl > 0 ? sprintf("%.1f (%.1f+%.1f+%.1f)", fl, ph(row, "ours1f", mode, "topo"), ph(row, "ours1f", mode, "interp"), ph(row, "ours1f", mode, "limit")) : "-"),
            (fl > 0 && o > 0 ? sprintf("%.2f", fl / o) : "-"),
            (tb > 0 ? sprintf("%.1f (%.1f+%.1f)", tb, ph(row, "ours1t", mode, "lbuild"), ph(row, "ours1t", mode, "leval")) : "-")
    }
}
END {
    printf "\n### Refinement and limit: results (ms, one thread unless stated)\n"
    timetable("cold", "Cold: one run in a fresh process (page faults included)")
    timetable("warm", "Warm: minimum over repeats with freed memory kept resident")
    printf "\n(page faults after the first repeat: %d of %d warm processes had any, at most %d)\n", nfaulty, nwarm, maxf
    if (npair) pairtable()
    if (("thp" in modes)) timetable("thp", "Cold with transparent huge pages (GLIBC_TUNABLES=glibc.malloc.hugetlb=1, both peers; informative)")

    printf "\n#### Peak memory (ru_maxrss of a cold process, MB; \"delta\" subtracts the rss before the first phase)\n\n"
    printf "| row | OSD peak | ours peak | **ours/OSD** | OSD delta | ours delta | **ours/OSD delta** | ours peak, full last level | ours/OSD, full last level | ours validate ms | ours topo0 ms | OSD create ms | limit positions agree |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        op = g(row, "osd", "cold", "peak_kb") / 1024; sp = g(row, "ours1", "cold", "peak_kb") / 1024
        od = op - g(row, "osd", "cold", "base_kb") / 1024; sd = sp - g(row, "ours1", "cold", "base_kb") / 1024
        a = g(row, "osd", "cold", "sumsq"); b = g(row, "ours1", "cold", "sumsq")
        ca = g(row, "osd", "cold", "checksum"); cb = g(row, "ours1", "cold", "checksum")
        d = div(a > b ? a - b : b - a, a); d2 = (ca > cb ? ca - cb : cb - ca) / (a > 0 ? sqrt(a) : 1)
        fp = g(row, "ours1f", "cold", "peak_kb") / 1024
        printf "| %s | %.1f | %.1f | **%.2f** | %.1f | %.1f | **%.2f** | %.1f | %.2f | %.1f | %.1f | %.1f | %s |\n", row, op, sp,
            (op > 0 ? sp / op : 0), od, sd, (od > 0 ? sd / od : 0), fp, (op > 0 ? fp / op : 0),
            g(row, "ours1", "cold", "validate_ms"), g(row, "ours1", "cold", "topo0_ms"),
            g(row, "osd", "cold", "first_create_ms"), (d < 1e-9 && d2 < 1e-9 ? "yes" : sprintf("NO (%.1e)", d))
    }

    printf "\n#### Two threads (ours, total ms)\n\n"
    printf "| row | cold 1 thread | cold 2 threads | **cold speed-up** | warm 1 thread | warm 2 threads | **warm speed-up** | 2 threads / OSD cold | 2 threads / OSD warm |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        c1 = ph(row, "ours1", "cold", "total"); c2 = ph(row, "ours2", "cold", "total")
        w1 = ph(row, "ours1", "warm", "total"); w2 = ph(row, "ours2", "warm", "total")
        printf "| %s | %.1f | %.1f | **%.2f** | %.1f | %.1f | **%.2f** | %.2f | %.2f |\n", row, c1, c2,
            (c2 > 0 ? c1 / c2 : 0), w1, w2, (w2 > 0 ? w1 / w2 : 0),
            div(c2, ph(row, "osd", "cold", "total")), div(w2, ph(row, "osd", "warm", "total"))
    }
    printf "\n(refinement section wall time %s)\n", elapsed
}
